"""``dse optimize``: a multi-objective search over a design space (resumable)."""

from __future__ import annotations

import json

from .common import format_value


HELP = "multi-objective search over a design space (resumable)"
DESCRIPTION = ("Search the design space of a search file for the non-dominated designs of each "
               "workload (auto: Pareto local search on a finite space, Optuna's TPE otherwise; "
               "screen: analytic | vector times the whole space first). Points go to DIR/results.sqlite (the sweep "
               "store: a point stored by a sweep or an earlier search is not evaluated again); the "
               "fronts to DIR/front.json and the hypervolume after each evaluation to "
               "DIR/history.json. Rerunning resumes. See docs/optimize.md.")


def add_arguments(p) -> None:
    """The arguments of ``dse optimize`` on the parser ``p``."""
    p.add_argument("file", help="search YAML file (e.g. sweeps/search-paper.yaml)")
    p.add_argument("--out", metavar="DIR", required=True, help="results folder")
    p.add_argument("--jobs", type=int, default=None, metavar="K",
                   help="local worker processes (default: one per core; 1 runs in this "
                        "process); results do not depend on it")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="evaluate on a dask.distributed scheduler, e.g. tcp://10.0.0.5:8786")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--json", action="store_true", help="print one JSON object (the fronts)")


def run(args) -> int:
    """Run (or resume) the search of ``args`` and print each workload's front (or, with
    ``--json``, front.json); exit status 0."""
    from ..optimize import run_search
    from ..optimize.outputs import front_of
    s = run_search(args.file, args.out, jobs=args.jobs, scheduler=args.scheduler,
                   progress=not args.quiet)
    if args.json:
        from pathlib import Path
        print(json.dumps(json.loads((Path(args.out) / "front.json").read_text()),
                         sort_keys=True))
        return 0
    screened = f", {s.screened_now} screened" if s.screened_now else ""
    print(f"search {s.name}: {s.evaluated_now} points evaluated now{screened} ({s.failed_now} "
          f"failed), {s.reused} reused from the store; {s.wall_s:.2f} s on {s.executor}")
    from ..optimize.spec import load_search
    spec = load_search(args.file)
    for w in s.workloads:
        front = front_of(w, spec.objectives)
        if w.screen is not None:
            sc = w.screen
            print(f"  workload {w.label}: screened {sc['timed']} of {sc['designs']} designs "
                  f"with the {sc['tier']} tier ({sc['exact']} exact; apart from the budget); "
                  + ("the front is exact" if w.front_exact else "the front is not proven "
                     "exact"))
        print(f"  workload {w.label}: {len(w.evaluations)} evaluations ({w.algorithm}), "
              f"{len(front)} on the front ({w.proposals} proposals: {w.repeats} repeats, "
              f"{w.dropped} dropped by constraints, {w.invalid} not valid machines"
              + (f"; {w.excluded} designs met that are no point, never proposed"
                 if w.excluded else "") + ")")
        if w.first_invalid:
            print(f"    first invalid proposal: {w.first_invalid}")
        for e in front[:5]:
            objs = ", ".join(f"{k} {v:.6g}" for k, v in e.objectives.items())
            pars = ", ".join(f"{k}={format_value(v)}" for k, v in e.parameters.items())
            print(f"    point {e.point_index}: {objs}  ({pars})")
        if len(front) > 5:
            print(f"    ... {len(front) - 5} more in {args.out}/front.json")
    print(f"  -> {args.out}/front.json, {args.out}/history.json; dse report {args.out}")
    return 0

