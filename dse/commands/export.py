"""``dse export``: a sweep's results table as CSV (or Parquet, with pyarrow)."""

from __future__ import annotations

from .common import add_json_arg, print_json


HELP = "export sweep results to CSV or Parquet"
DESCRIPTION = ("Write the points table of a sweep's DIR/results.sqlite, one row per point in index "
               "order, for pandas and friends.")


def add_arguments(p) -> None:
    """The arguments of ``dse export`` on the parser ``p``."""
    p.add_argument("dir", metavar="DIR", help="a sweep's results folder (or its results.sqlite)")
    p.add_argument("--csv", metavar="FILE", help="write CSV here")
    p.add_argument("--parquet", metavar="FILE", help="write Parquet here (needs pyarrow)")
    add_json_arg(p)


def run(args) -> int:
    """Write the CSV and/or Parquet files ``args`` asks for; exit status 0.  Parquet
    without pyarrow is refused before anything is written."""
    from pathlib import Path

    from ..errors import InputError
    from ..sweep.export import export_csv, export_parquet, require_pyarrow
    from ..sweep.store import Store
    if not args.csv and not args.parquet:
        raise InputError("nothing to write", source="command line",
                         fix="give --csv FILE and/or --parquet FILE")
    if args.parquet:
        require_pyarrow(args.parquet)          # refuse before writing anything
    store = Store.open_existing(Path(args.dir))
    written = []
    try:
        if args.csv:
            written.append({"file": args.csv, "format": "csv",
                            "rows": export_csv(store, Path(args.csv))})
        if args.parquet:
            written.append({"file": args.parquet, "format": "parquet",
                            "rows": export_parquet(store, Path(args.parquet))})
    finally:
        store.close()
    if args.json:
        print_json({"files": written})
    else:
        for w in written:
            print(f"{w['file']}: {w['rows']} rows")
    return 0
