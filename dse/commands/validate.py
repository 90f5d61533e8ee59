"""``dse validate``: check config files and print what is wrong."""

from __future__ import annotations

import sys

from ..errors import InputError


def register(sub) -> None:
    p = sub.add_parser("validate", help="check model, scene or sweep files",
                       description="Check config files (machine models, scenes, and the kinds "
                                   "later commands add); prints what is wrong and exits 2 if "
                                   "any file is bad.")
    p.add_argument("files", nargs="+", help="YAML files")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..validate import validate_file
    problems = 0
    for path in args.files:
        try:
            kind = validate_file(path)
            print(f"{path}: ok ({kind})")
        except InputError as exc:
            print(f"error: {exc}", file=sys.stderr)
            problems += 1
    return 2 if problems else 0
