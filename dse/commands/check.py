"""``dse check FILE``: modelled figures against an expectations file (regression test)."""

from __future__ import annotations

import sys

from .common import add_json_arg, print_json

#: Exit statuses: 0 every pinned field within its tolerance (or --update), 1 some moved,
#: 2 bad input.
EXIT_OK, EXIT_MOVED = 0, 1


HELP = "check modelled figures against an expectations file"
DESCRIPTION = ("Run every case of an expectations file (models, scenes, --set overrides and the "
               "result fields to pin, each with an absolute or relative tolerance; docs/check.md) "
               "and print what moved, by how much and in which unit. Exit status: 0 all within "
               "tolerance, 1 something moved, 2 bad input. --update rewrites the expected values "
               "instead.")


def add_arguments(p) -> None:
    """The arguments of ``dse check`` on the parser ``p``."""
    from ..tiers.dispatch import FIDELITIES
    p.add_argument("file", help="expectations file (YAML or JSON), e.g. "
                                "tests/golden/timing.json")
    p.add_argument("--update", action="store_true",
                   help="rewrite the file's expected values with the current ones "
                        "(atomically; the tolerances and cases are kept) and exit 0")
    p.add_argument("--fidelity", default=None,
                   choices=FIDELITIES,
                   help="run every case on this tier instead of the file's")
    p.add_argument("--all", action="store_true", help="list every field, not only those "
                                                      "that moved")
    add_json_arg(p)


def run(args) -> int:
    """Check (or ``--update``) the expectations file of ``args`` and print what moved;
    exit status EXIT_OK, or EXIT_MOVED when a pinned field moved."""
    from ..expect.run import run_check
    from ..expect.table import rows_table
    report = run_check(args.file, fidelity=args.fidelity, update=args.update)
    if args.json:
        print_json(report.to_json())
    else:
        shown = report.rows if args.all else report.moved
        if shown:
            print(rows_table(shown))
        verdict = (f"{len(report.moved)} of {len(report.rows)} pinned fields moved"
                   if report.moved else f"all {len(report.rows)} pinned fields within "
                                        "tolerance")
        print(f"{args.file}: {verdict}" + ("; expected values rewritten" if args.update
                                           else ""))
    if report.moved and not args.update:
        print(f"error: {len(report.moved)} pinned field(s) moved (dse check {args.file} "
              "--update accepts the new values)", file=sys.stderr)
        return EXIT_MOVED
    return EXIT_OK
