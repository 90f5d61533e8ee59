"""``dse validate``: check config files and print what is wrong."""

from __future__ import annotations

import sys

from ..errors import InputError
from .common import add_json_arg, print_json


HELP = "check config files (models, scenes, sweeps, ...)"
DESCRIPTION = ("Check config files by their kind (machine models, scenes, sweeps, searches, "
               "calibrations, expectations files); prints what is wrong and exits 2 if any file is "
               "bad.")


def add_arguments(p) -> None:
    """The arguments of ``dse validate`` on the parser ``p``."""
    p.add_argument("files", nargs="+", help="YAML files")
    add_json_arg(p)


def run(args) -> int:
    """Validate every file of ``args``, printing each verdict and warning; exit status
    0, or 2 when any file is bad (every file is checked)."""
    from ..config.validate import validate_file
    problems = 0
    files = []
    for path in args.files:
        try:
            warnings: list = []
            kind = validate_file(path, warnings)
            for w in warnings:
                print(f"warning: {w}", file=sys.stderr)
            files.append({"file": path, "ok": True, "kind": kind, "warnings": warnings})
            if not args.json:
                print(f"{path}: ok ({kind})")
        except InputError as exc:
            files.append({"file": path, "ok": False, "error": str(exc)})
            print(f"error: {exc}", file=sys.stderr)
            problems += 1
    if args.json:
        print_json({"ok": not problems, "files": files})
    return 2 if problems else 0
