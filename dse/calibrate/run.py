"""One calibration from a loaded file to its outcome (pure: no file is written here).

build the problem -> place the walkers -> sample -> check convergence ->
(only if converged) summarise, fit the observations, predict.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from ..config.calibration import CalibrationFile
from .diagnostics import Convergence, check_convergence
from .predict import draw_indices, observation_fit, predictive_bands
from .problem import Problem, build_problem
from .sampler import Chain, MapFn, run_ensemble, seed_streams
from .start import initial_walkers
from .summary import kept_samples, quantile_summary

__all__ = ["CalibrationOutcome", "calibrate", "to_natural"]


@dataclass(frozen=True)
class CalibrationOutcome:
    """A finished run.  ``summary``, ``fit`` and ``predictions`` are None when it did not converge.

    chain_x: (steps, walkers, ndim) in the keys' own units (ns, MB/s, ...).
    """
    problem: Problem
    chain: Chain
    chain_x: np.ndarray
    convergence: Convergence
    seed: int
    summary: Optional[dict]
    fit: Optional[list]
    predictions: Optional[list]
    wall_s: float

    @property
    def converged(self) -> bool:
        """True when every convergence check passed (a posterior is reported)."""
        return self.convergence.converged


def to_natural(problem: Problem, chain_u: np.ndarray) -> np.ndarray:
    """Sampler coordinates to the keys' own units (exp for log-uniform priors)."""
    out = np.array(chain_u, dtype=float, copy=True)
    for d, prior in enumerate(problem.priors):
        if prior.log_scale:
            out[..., d] = np.exp(out[..., d])
    return out


def calibrate(cal: CalibrationFile, map_fn: MapFn = map,
              progress: Optional[Callable[[str], None]] = None) -> CalibrationOutcome:
    """Sample the posterior of ``cal``'s parameters and, if it converged, summarise it.

    ``map_fn`` evaluates the log-posterior over a batch (builtin ``map``, or
    :func:`dse.calibrate.executor.executor_map`'s); ``progress`` receives one-line
    messages.  Returns the :class:`CalibrationOutcome`; the same file and seed give the
    same chain.  Raises InputError for a bad file (before any sampling).
    """
    t0 = time.perf_counter()
    say = progress or (lambda msg: None)
    cfg = cal.cfg
    problem = build_problem(cal)
    start_rng, sampler_rs = seed_streams(cfg.seed)
    walkers = cfg.n_walkers
    say(f"{cal.name}: {len(problem.keys)} parameter(s), {len(problem.likelihood.observations)} "
        f"observation(s), fidelity {cfg.fidelity}; {walkers} walkers x {cfg.steps} steps, "
        f"seed {cfg.seed}")
    start = initial_walkers(problem.posterior, problem.priors, walkers, start_rng, map_fn)
    chain = run_ensemble(problem.posterior, start, cfg.steps, sampler_rs, cfg.move, map_fn,
                         progress=lambda i, n: say(f"  step {i}/{n}"))
    chain_x = to_natural(problem, chain.chain_u)
    conv = check_convergence(chain.chain_u, chain.acceptance, cfg.n_burn, problem.keys,
                             cfg.convergence.tau_multiple, cfg.convergence.burn_tau_multiple,
                             (cfg.convergence.acceptance_min, cfg.convergence.acceptance_max))
    summary = fit = predictions = None
    if conv.converged:
        samples = kept_samples(chain_x, cfg.n_burn, cfg.thin)
        summary = {}
        for d, (key, prior) in enumerate(zip(problem.keys, problem.priors)):
            stats = quantile_summary(samples[:, d])
            stats["tau_steps"] = conv.tau[d]
            stats["ess"] = conv.ess[d]
            stats["prior"] = prior.as_dict()
            summary[key] = stats
        lp = kept_samples(chain.log_prob[..., None], cfg.n_burn, cfg.thin)[:, 0]
        best = samples[int(np.argmax(lp))]
        for d, key in enumerate(problem.keys):
            summary[key]["max_posterior"] = float(best[d])
        draws = cfg.predict.draws if cfg.predict is not None else 200
        picked = samples[draw_indices(len(samples), draws)]
        fit = observation_fit(problem.forward, problem.likelihood.observations, picked)
        if problem.predict_points:
            say(f"  predicting {len(problem.predict_points)} configuration(s) from "
                f"{len(picked)} posterior draws")
            predictions = predictive_bands(problem.predict_forward, problem.predict_points,
                                           picked, problem.published)
    return CalibrationOutcome(problem=problem, chain=chain, chain_x=chain_x, convergence=conv,
                              seed=cfg.seed, summary=summary, fit=fit, predictions=predictions,
                              wall_s=time.perf_counter() - t0)
