"""``dse bench``: every fidelity tier on a committed set of design points."""

from __future__ import annotations

import sys
from pathlib import Path

#: The committed design points, in sweeps/bench/ (dse.io.shipped: a checkout's folder or the
#: installed wheel's copy, so the command works from any folder).
from ..io.shipped import sweeps_dir
from .common import add_json_arg, print_json

SWEEPS = {False: sweeps_dir() / "bench/tiers.yaml", True: sweeps_dir() / "bench/quick.yaml"}


HELP = "benchmark the fidelity tiers: run time against error"
DESCRIPTION = ("Run every tier (analytic, vector, sampled, auto, event) on the design points of a "
               "sweep file, compare each with the event tier, time the event kernel against SimPy "
               "and the renderer against VTK, and write summary.md, summary.json and "
               "runtime_vs_error.png under --out.")


def add_arguments(p) -> None:
    """The arguments of ``dse bench`` on the parser ``p``."""
    p.add_argument("--quick", action="store_true",
                   help="the 6-point set (sweeps/bench/quick.yaml), 3 seeds of the sampled "
                        "tier, small kernel and renderer runs: about a minute")
    p.add_argument("--sweep", default=None,
                   help="design points (default: sweeps/bench/tiers.yaml, or quick.yaml "
                        "with --quick)")
    p.add_argument("--out", default="reports/bench", help="output folder (default: reports/bench)")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    p.add_argument("--strict", action="store_true",
                   help="exit 1 when a target of the benchmark is missed (the targets are "
                        "in summary.md); by default a missed target is reported, exit 0")
    add_json_arg(p)


def run(args) -> int:
    """``dse bench``: run the benchmark (:func:`dse.bench.tiers.run_bench`), write its
    report, print the files (or JSON); exit status 1 with --strict when a target is missed,
    else 0."""
    from ..bench.report import write_report
    from ..bench.tiers import run_bench
    from ..errors import InputError
    sweep = Path(args.sweep) if args.sweep else SWEEPS[args.quick]
    if not sweep.exists():
        raise InputError("sweep file not found", source="--sweep", value=str(sweep),
                         fix="give --sweep FILE (the committed ones are in sweeps/bench/)")
    try:
        sweep = sweep.resolve().relative_to(Path.cwd())    # the report names it as typed
    except ValueError:
        pass
    say = None if args.quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))
    result = run_bench(sweep, quick=args.quick, progress=say)
    paths = write_report(Path(args.out), result)
    missed = [k for k, c in result["checks"].items() if c["met"] is False]
    if args.json:
        print_json({"files": [str(p) for p in paths], "checks": result["checks"],
                    "targets_missed": missed})
    else:
        for path in paths:
            print(path)
    if missed and (not args.quiet or args.strict):
        print("targets missed: " + ", ".join(missed), file=sys.stderr)
    return 1 if missed and args.strict else 0
