"""``dse reproduce``: the paper's claims, derived by the model, as a full report."""

from __future__ import annotations

import json
import sys
from pathlib import Path


HELP = "reproduce the paper's figures as a report"
DESCRIPTION = ("Derive the paper's 25 ms/frame and its other claims with the model (event model for "
               "the headline, exact tiers for the grids) and write reproduce.md, index.html, "
               "figures/ and results.json under --out, then print the headline. Deterministic: the "
               "same model gives the same files. --out is relative to the current folder, in a "
               "checkout or not.")


def add_arguments(p) -> None:
    """The arguments of ``dse reproduce`` on the parser ``p``."""
    p.add_argument("--out", default="reports/reproduce",
                   help="output folder (default: reports/reproduce under the current folder)")
    p.add_argument("--model", default=None,
                   help="machine model (default: the built-in defaults, which equal "
                        "models/akashi92.yaml but for its memory part)")
    p.add_argument("--format", default="png", choices=("png", "svg"),
                   help="figure format (default: png)")
    p.add_argument("--bench", default=None, metavar="PATH",
                   help="benchmark results to show (default: reports/bench when it exists)")
    p.add_argument("--no-images", action="store_true",
                   help="leave out the rendered frames and the renderer's image study")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (the headline, the files written) instead "
                        "of text")


def run(args) -> int:
    """Reproduce the paper into ``args.out`` and print the headline (or its JSON); exit
    status 0 (bad input raises InputError: status 2)."""
    from ..report.reproduce.run import run_reproduce
    progress = None if args.quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))
    paths = run_reproduce(out_dir=Path(args.out), model=args.model, progress=progress,
                          fmt=args.format, bench=Path(args.bench) if args.bench else None,
                          study=not args.no_images)
    from ..report.reproduce.compose import headline, headline_text
    out = Path(args.out)
    data = json.loads((out / "results.json").read_text())
    page = out / "index.html"
    if args.json:
        from .common import print_json
        print_json({"headline": headline(data), "report": str(page),
                    "files": [str(p) for p in paths]})
        return 0
    for p in paths:
        if p.parent.name != "figures":
            print(p)
    print()
    print(headline_text(data))
    print(f"report:         {page} (and {out / 'reproduce.md'})")
    return 0
