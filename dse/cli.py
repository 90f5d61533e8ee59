"""Command line: argument parsing and printing only; the work is done by library calls.

Exit status: 0 success; 2 bad input (one message on stderr, no traceback);
130 interrupted.  Each subcommand lives in ``dse/commands/<name>.py``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from . import __version__
from .errors import InputError

__all__ = ["main", "build_parser"]


def build_parser() -> argparse.ArgumentParser:
    from .commands import COMMANDS
    parser = argparse.ArgumentParser(
        prog="dse", description="Design-space explorer for volume-rendering hardware "
                                "(first machine: Akashi et al.'s ray-casting computer).")
    parser.add_argument("--version", action="version", version=f"dse {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        command = importlib.import_module(f".commands.{name}", __package__)
        p = sub.add_parser(name, help=command.HELP, description=command.DESCRIPTION)
        command.add_arguments(p)
        p.set_defaults(func=command.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        # a sweep's interrupt says how many points are stored (dse.sweep.run)
        print(str(exc) if str(exc) else "interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
