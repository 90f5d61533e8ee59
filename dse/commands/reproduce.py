"""``dse reproduce``: the paper's headline figures, derived by the event model."""

from __future__ import annotations

import sys
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("reproduce", help="reproduce the paper's headline figures",
                       description="Derive the paper's 25 ms/frame with the event model "
                                   "(cross-checked by the closed form) and write the report "
                                   "(Markdown and JSON) under --out.")
    p.add_argument("--out", default="reports/reproduce",
                   help="output folder (default: reports/reproduce)")
    p.add_argument("--model", default=None,
                   help="machine model (default: the built-in defaults, which equal "
                        "models/akashi92.yaml)")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..reproduce import run_reproduce
    progress = None if args.quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))
    paths = run_reproduce(out_dir=Path(args.out), model=args.model, progress=progress)
    for p in paths:
        print(p)
    return 0
