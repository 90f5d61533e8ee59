"""``dse sweep``: run (or resume) a parameter sweep into an SQLite store."""

from __future__ import annotations

import sys

from .common import add_json_arg, print_json

#: Exit statuses (also in docs/sweeps.md): 0 every point done, 1 some points failed
#: (their errors are in the table), 2 bad input (nothing ran), 130 interrupted.
EXIT_OK, EXIT_FAILED_POINTS = 0, 1


HELP = "run a parameter sweep (resumable)"
DESCRIPTION = ("Expand and validate every point of a sweep file, then evaluate the points not yet "
               "stored in DIR/results.sqlite. Rerunning (or --resume) skips stored points. Exit "
               "status: 0 all points done, 1 some points failed, 2 bad input.")


def add_arguments(p) -> None:
    """The arguments of ``dse sweep`` on the parser ``p``."""
    p.add_argument("file", help="sweep YAML file (e.g. sweeps/paper-axes.yaml)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="results folder (default: out/<sweep file name>)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="local worker processes (default: one per core; 1 runs in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on a dask.distributed scheduler, e.g. tcp://10.0.0.5:8786 "
                        "(overrides the file's executor:)")
    p.add_argument("--resume", action="store_true",
                   help="continue a sweep in DIR (a plain rerun does the same: stored points "
                        "are always skipped)")
    p.add_argument("--retry-failed", action="store_true",
                   help="evaluate again the points stored as failed (by default a rerun keeps "
                        "them, so the table stays the same)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_json_arg(p)


def _report(s) -> str:
    """The run summary ``s`` as the lines ``dse sweep`` prints (with the first failures)."""
    lines = [f"sweep {s.name}: {s.planned} points ({s.candidates} candidates, {s.dropped} "
             f"dropped by constraints, {s.duplicates} duplicates)",
             f"  this run: {s.ran} evaluated ({s.failed_now} failed"
             + (f", {s.retried} of them retried" if s.retried else "")
             + f"), {s.already_stored} already stored; {s.wall_s:.2f} s on {s.executor}",
             f"  stored: {s.stored_done} done, {s.stored_failed} failed -> {s.db_path}"]
    for index, error in s.first_failures:
        lines.append(f"  point {index} failed: {error}")
    if s.stored_failed > len(s.first_failures):
        lines.append(f"  ... and {s.stored_failed - len(s.first_failures)} more failed points "
                     "(dse export DIR --csv FILE lists them)")
    return "\n".join(lines)


def run(args) -> int:
    """Run the sweep of ``args``; exit status 0 when every point is done, 1 when some
    failed (bad input raises InputError, which the CLI turns into status 2)."""
    from ..sweep.run import run_sweep
    summary = run_sweep(args.file, args.out, jobs=args.jobs, scheduler=args.scheduler,
                        progress=not args.quiet, retry_failed=args.retry_failed)
    if args.json:
        import dataclasses
        print_json({**dataclasses.asdict(summary), "complete": summary.complete})
    else:
        print(_report(summary))
    if summary.stored_failed:
        print(f"error: {summary.stored_failed} of {summary.planned} points failed",
              file=sys.stderr)
        return EXIT_FAILED_POINTS
    return EXIT_OK
