"""``dse calibrate``: Bayesian calibration of model parameters from measurements (emcee)."""

from __future__ import annotations

import sys
from pathlib import Path

from .common import add_json_arg, print_json

#: Exit status of a run whose chain did not converge (no posterior is reported).
EXIT_NOT_CONVERGED = 3


HELP = "fit model parameters to measurements (Bayesian, emcee)"
DESCRIPTION = ("Sample the posterior of the free parameters of a calibration file (priors, "
               "observations, fidelity, walkers, steps, seed) with emcee, check convergence and "
               "write the chain, summary.json, summary.md, a corner plot and posterior-predictive "
               "bands under --out. Exit status: 0 converged; 2 bad input; 3 not converged (no "
               "summary is written; the message says what to change).")


def add_arguments(p) -> None:
    """The arguments of ``dse calibrate`` on the parser ``p``."""
    p.add_argument("file", help="calibration YAML file (e.g. sweeps/calibrate/*.yaml)")
    p.add_argument("--out", default=None,
                   help="output folder (default: reports/calibrate/NAME, NAME the file's name)")
    p.add_argument("--jobs", type=int, default=1,
                   help="worker processes for the log-probability evaluations (default 1: in "
                        "this process; more pays off only for the event tier)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="evaluate on a Dask scheduler (tcp://HOST:PORT) instead")
    p.add_argument("--quiet", action="store_true", help="no progress messages")
    add_json_arg(p)


def run(args) -> int:
    """Calibrate the file of ``args``, write its outputs and print the posterior;
    exit status 0 when the chain converged, EXIT_NOT_CONVERGED otherwise."""
    from ..calibrate import calibrate
    from ..calibrate.executor import executor_map
    from ..calibrate.report import refusal_message
    from ..config.calibration import load_calibration
    from ..io.calibration_out import write_calibration
    cal = load_calibration(args.file)
    out = Path(args.out) if args.out else Path("reports") / "calibrate" / cal.name
    progress = None if args.quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))
    with executor_map(args.jobs, args.scheduler) as map_fn:
        outcome = calibrate(cal, map_fn=map_fn, progress=progress)
    paths = write_calibration(outcome, out)
    if args.json:
        print_json({"converged": bool(outcome.converged),
                    "error": None if outcome.converged else refusal_message(outcome),
                    "parameters": ({k: outcome.summary[k] for k in outcome.problem.keys}
                                   if outcome.converged else None),
                    "files": [str(p) for p in paths]})
    if not outcome.converged:
        print(f"error: {refusal_message(outcome)}", file=sys.stderr)
        print(f"(diagnostics and the chain are in {out}; no summary was written)",
              file=sys.stderr)
        return EXIT_NOT_CONVERGED
    if args.json:
        return 0
    width = max(len(k) for k in outcome.problem.keys)
    print(f"{'parameter':<{width}}  {'median':>12}  90 % interval")
    for key in outcome.problem.keys:
        s = outcome.summary[key]
        print(f"{key:<{width}}  {s['median']:>12.6g}  [{s['q05']:.6g}, {s['q95']:.6g}]")
    for p in paths:
        print(p)
    return 0
