"""``dse stress``: the fixed stress matrix, and its report in reports/stress/."""

from __future__ import annotations

import sys
from pathlib import Path

from .common import add_json_arg, print_json


HELP = "run the stress matrix (extreme and hostile input) and write reports/stress/"
DESCRIPTION = ("Run a fixed matrix of extreme and hostile inputs (opacities 0 ... 1, odd n, thin "
               "volumes, fixed-point words, huge screens, hostile YAML and volume files) and a "
               "100,000-point analytic sweep; write README.md and stress.json under --out.  Exit 1 "
               "if any case broke.")


def add_arguments(p) -> None:
    """The arguments of ``dse stress`` on the parser ``p``."""
    from ..stress.matrix import CATEGORIES
    p.add_argument("--out", default="reports/stress", help="output folder (default: "
                                                           "reports/stress)")
    p.add_argument("--only", action="append", choices=sorted(CATEGORIES), default=None,
                   help="run only this category (repeatable)")
    p.add_argument("--no-load", action="store_true", help="skip the 100,000-point sweep")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    add_json_arg(p)


def run(args) -> int:
    """Run the stress matrix of ``args`` and write its report; exit status 1 when a
    case broke, else 0."""
    from ..errors import InputError
    from ..stress.run import run_stress, write_report
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError("is not a folder", source="--out", value=str(out))
    res = run_stress(args.only, load=not args.no_load,
                     progress=(lambda m: None) if args.quiet else
                     (lambda m: print(m, file=sys.stderr if args.json else sys.stdout)))
    write_report(res, out)
    if args.json:
        print_json({"cases": sum(c["tried"] for c in res["categories"]),
                    "broken": res["broken"], "files": [str(out / "README.md"),
                                                      str(out / "stress.json")],
                    "result": res})
        return 1 if res["broken"] else 0
    print(f"stress: {sum(c['tried'] for c in res['categories'])} cases, {res['broken']} broken "
          f"-> {out / 'README.md'}")
    return 1 if res["broken"] else 0
