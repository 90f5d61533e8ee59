"""Convergence diagnostics: autocorrelation time, acceptance, effective sample size.

A posterior is reported only when every check passes:

- the kept chain (after burn-in) is at least ``tau_multiple`` (>= 50)
  integrated autocorrelation times long, for every parameter;
- the burn-in is at least ``burn_tau_multiple`` autocorrelation times;
- the mean acceptance fraction is inside [acceptance_min, acceptance_max];
- every autocorrelation time could be estimated (walkers that never move
  give none).

Each failed check comes with what to change.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Convergence", "check_convergence", "autocorr_times"]


@dataclass(frozen=True)
class Convergence:
    """The verdict and the figures behind it (tau in steps, per parameter)."""
    converged: bool
    tau: tuple[float, ...]
    ess: tuple[float, ...]
    acceptance_mean: float
    acceptance_min: float
    acceptance_max: float
    kept_steps: int
    burn: int
    problems: tuple[str, ...] = field(default_factory=tuple)

    def as_dict(self, keys) -> dict:
        """JSON-safe figures, per parameter where they are per parameter."""
        def num(v):
            """``v`` as a float, or None when it is not finite (JSON has no NaN)."""
            return float(v) if math.isfinite(v) else None
        return {"converged": self.converged, "problems": list(self.problems),
                "tau_steps": {k: num(t) for k, t in zip(keys, self.tau)},
                "ess": {k: num(e) for k, e in zip(keys, self.ess)},
                "kept_steps": self.kept_steps, "burn": self.burn,
                "kept_over_tau": {k: (num(self.kept_steps / t) if t > 0 else None)
                                  for k, t in zip(keys, self.tau)},
                "acceptance_mean": self.acceptance_mean,
                "acceptance_min": self.acceptance_min, "acceptance_max": self.acceptance_max}


def autocorr_times(chain: np.ndarray) -> np.ndarray:
    """Integrated autocorrelation time of each parameter of a (steps, walkers, ndim) chain.

    NaN where it cannot be estimated (a parameter whose walkers never moved).
    """
    import emcee
    steps, walkers, ndim = chain.shape
    out = np.full(ndim, np.nan)
    for d in range(ndim):
        x = chain[:, :, d]
        if steps < 2 or not np.all(np.isfinite(x)) or np.all(np.ptp(x, axis=0) == 0):
            continue
        # emcee logs (not warns) a short-chain note when quiet=True; the length rule is
        # applied by check_convergence with its own message, so silence emcee's.
        log = logging.getLogger("emcee.autocorr")
        level = log.level
        log.setLevel(logging.ERROR)
        try:
            with np.errstate(invalid="ignore", divide="ignore"):
                tau = emcee.autocorr.integrated_time(x[:, :, None], tol=0, quiet=True)[0]
        finally:
            log.setLevel(level)
        out[d] = tau if np.isfinite(tau) and tau > 0 else np.nan
    return out


def check_convergence(chain_u: np.ndarray, acceptance: np.ndarray, burn: int, keys,
                      tau_multiple: float = 50.0, burn_tau_multiple: float = 2.0,
                      acceptance_range: tuple[float, float] = (0.1, 0.9)) -> Convergence:
    """Apply the convergence rules (see the module docstring) to ``chain_u`` (steps,
    walkers, ndim, in the sampler's coordinates) with per-walker ``acceptance``
    fractions, ``burn`` burn-in steps and the parameter names ``keys``: a
    :class:`Convergence` whose ``problems`` say what to change when it failed."""
    steps, walkers, _ = chain_u.shape
    kept = chain_u[burn:]
    tau = autocorr_times(kept)
    ess = tuple(float(walkers * kept.shape[0] / t) if np.isfinite(t) else float("nan")
                for t in tau)
    acc = np.asarray(acceptance, dtype=float)
    acc_mean = float(acc.mean()) if acc.size else 0.0
    problems = []
    for key, t in zip(keys, tau):
        if not np.isfinite(t):
            problems.append(f"the autocorrelation time of {key} cannot be estimated (its "
                            "walkers did not move): check that the observations can be "
                            "reached inside the priors, or widen the priors")
    finite = [t for t in tau if np.isfinite(t)]
    if finite:
        t_max = max(finite)
        worst = keys[int(np.nanargmax(tau))]
        n_kept = kept.shape[0]
        if n_kept < tau_multiple * t_max:
            need = int(math.ceil(tau_multiple * t_max * 1.2)) + burn
            problems.append(
                f"the chain is too short: {n_kept} steps after burn-in are "
                f"{n_kept / t_max:.1f} autocorrelation times of {worst} (tau = {t_max:.1f} "
                f"steps), fewer than the {tau_multiple:g} required: raise steps to at least "
                f"{need}, or add walkers, or narrow the priors")
        if burn < burn_tau_multiple * t_max:
            problems.append(
                f"the burn-in of {burn} steps is shorter than {burn_tau_multiple:g} "
                f"autocorrelation times ({burn_tau_multiple * t_max:.0f} steps): raise burn to "
                f"at least {int(math.ceil(burn_tau_multiple * t_max * 1.2))} (and steps with it)")
    lo, hi = acceptance_range
    if acc_mean < lo:
        problems.append(
            f"the mean acceptance fraction {acc_mean:.3f} is below {lo:g}: the walkers rarely "
            "move (a posterior much narrower than the priors, several separate modes, or a "
            "likelihood with steps): narrow the priors, add walkers, or try move: stretch")
    elif acc_mean > hi:
        problems.append(
            f"the mean acceptance fraction {acc_mean:.3f} is above {hi:g}: nearly every move "
            "is accepted, as when the observations do not constrain the parameters: check "
            "that the observations depend on them, or narrow the priors")
    return Convergence(converged=not problems, tau=tuple(float(t) for t in tau), ess=ess,
                       acceptance_mean=acc_mean,
                       acceptance_min=float(acc.min()) if acc.size else 0.0,
                       acceptance_max=float(acc.max()) if acc.size else 0.0,
                       kept_steps=int(kept.shape[0]), burn=int(burn), problems=tuple(problems))
