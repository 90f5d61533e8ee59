"""``dse report DIR``: a sweep's results as a readable report (Markdown and HTML)."""

from __future__ import annotations

import sys
from pathlib import Path

from .common import add_json_arg


HELP = "write a report (HTML and Markdown) of a sweep's results"
DESCRIPTION = ("Read DIR/results.sqlite and write index.html (self-contained) and report.md with "
               "figures under --out. The same results give the same files.")


def add_arguments(p) -> None:
    """The arguments of ``dse report`` on the parser ``p``."""
    p.add_argument("dir", metavar="DIR", help="a sweep's results folder")
    p.add_argument("--out", default=None, help="report folder (default: DIR/report)")
    p.add_argument("--format", default="png", choices=("png", "svg"),
                   help="figure format (default: png)")
    p.add_argument("--point", type=int, default=None, metavar="INDEX",
                   help="point_index to draw the pipeline timeline of (default: the point "
                        "with the median frame time)")
    p.add_argument("--no-timeline", action="store_true",
                   help="leave out the pipeline timeline (the only part that re-runs the "
                        "event model)")
    p.add_argument("--bench", default=None, metavar="PATH",
                   help="benchmark results (folder or JSON file; default: reports/bench "
                        "when it exists)")
    p.add_argument("--calibration", action="append", default=[], metavar="PATH",
                   help="a dse calibrate output folder (or its predictive.json) whose "
                        "bands to show (repeatable)")
    p.add_argument("--sweep-file", default=None, metavar="FILE",
                   help="the sweep file, to rebuild a scene file's geometry for the "
                        "timeline (default: the path the store records)")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    add_json_arg(p)


def run(args) -> int:
    """Write the report of the results folder ``args.dir`` and print where it is (or the
    JSON of the files written); exit status 0 (bad input raises InputError: status 2)."""
    from ..report.exploration.build import report_sweep
    progress = None if args.quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))
    paths = report_sweep(Path(args.dir), Path(args.out) if args.out else None,
                         fmt=args.format, point=args.point, timeline=not args.no_timeline,
                         bench=Path(args.bench) if args.bench else None,
                         calibrations=[Path(c) for c in args.calibration],
                         sweep_file=Path(args.sweep_file) if args.sweep_file else None,
                         progress=progress)
    out = paths[-1].parent
    if args.json:
        from .common import print_json
        print_json({"report": str(out / "index.html"), "markdown": str(out / "report.md"),
                    "files": [str(p) for p in paths]})
        return 0
    print(f"{out / 'index.html'}")
    print(f"{out / 'report.md'} ({sum(1 for p in paths if p.parent.name == 'figures')} figures)")
    return 0
