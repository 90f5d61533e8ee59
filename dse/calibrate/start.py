"""Where the walkers start: a ball around the posterior mode, sized by the posterior.

Starting from prior draws wastes most of a run contracting the ensemble when
the posterior is much narrower than the prior (the usual case with a few
precise timings).  Instead: the best of a set of prior draws, refined by
Nelder-Mead, gives the mode; along each axis, bisection finds the step at
which the log-posterior drops by 1/2 (one standard deviation for a Gaussian;
the prior's width when the data do not constrain the axis); the walkers are a
Gaussian ball of that size, redrawn where the posterior is zero.  All draws
come from the Generator passed in.
"""

from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from ..errors import InputError
from .priors import Prior

__all__ = ["initial_walkers", "find_mode", "axis_scales"]

#: Stand-in for -log(0) in the optimiser (inf would make Nelder-Mead's arithmetic NaN).
_WALL = 1e300


def _eval(log_prob: Callable, rows: np.ndarray, map_fn) -> np.ndarray:
    """``log_prob`` of every row of ``rows`` through ``map_fn``, as an array."""
    return np.fromiter(map_fn(log_prob, [np.array(r, dtype=float) for r in rows]), dtype=float,
                       count=len(rows))


def find_mode(log_prob: Callable, priors: Sequence[Prior], rng: np.random.Generator,
              draws: int, map_fn=map) -> np.ndarray:
    """The posterior mode (approximately), in u: the best of ``draws`` prior draws (from
    ``rng``), refined by Nelder-Mead.  InputError when no draw has a finite posterior."""
    from scipy.optimize import minimize
    ndim = len(priors)
    cand = np.column_stack([p.sample_u(rng, draws) for p in priors])
    lp = _eval(log_prob, cand, map_fn)
    if not np.any(np.isfinite(lp)):
        raise InputError(f"none of {draws} draws from the priors gives a finite posterior "
                         "(every draw makes an invalid machine or an impossible prediction)",
                         fix="check that the priors cover valid values of their keys")
    x0 = cand[int(np.argmax(lp))]
    scales = np.array([p.scale_u for p in priors])

    def cost(u):
        """-log_prob at ``u``; _WALL where the posterior is zero."""
        v = log_prob(np.asarray(u, dtype=float))
        return -v if math.isfinite(v) else _WALL

    simplex = np.vstack([x0] + [x0 + 0.05 * scales[d] * np.eye(ndim)[d] for d in range(ndim)])
    res = minimize(cost, x0, method="Nelder-Mead",
                   options={"initial_simplex": simplex, "maxiter": 400 * ndim,
                            "xatol": 1e-10, "fatol": 1e-6})
    best = np.asarray(res.x, dtype=float)
    return best if cost(best) <= cost(x0) else x0


def axis_scales(log_prob: Callable, mode: np.ndarray, priors: Sequence[Prior]) -> np.ndarray:
    """Per axis, the distance from the mode at which log_prob drops by 1/2 (capped by the prior)."""
    top = log_prob(mode)
    out = np.empty(len(priors))
    for d, prior in enumerate(priors):
        cap = prior.scale_u
        found = []
        for sign in (1.0, -1.0):
            def drop(delta):
                """How far log_prob falls a step ``delta`` from the mode (inf: to zero)."""
                u = mode.copy()
                u[d] += sign * delta
                v = log_prob(u)
                return (top - v) if math.isfinite(v) else math.inf
            if drop(cap) <= 0.5:
                found.append(cap)
                continue
            lo, hi = cap * 1e-12, cap   # bisection in log(delta)
            for _ in range(48):
                mid = math.sqrt(lo * hi)
                if drop(mid) <= 0.5:
                    lo = mid
                else:
                    hi = mid
            found.append(lo)
        out[d] = max(min(found), cap * 1e-9)
    return out


def initial_walkers(log_prob: Callable, priors: Sequence[Prior], walkers: int,
                    rng: np.random.Generator, map_fn=map) -> np.ndarray:
    """(walkers, ndim) starting positions in u, every one with a finite posterior: a
    Gaussian ball around the mode (:func:`find_mode`) sized by :func:`axis_scales`,
    redrawn closer to the mode where the posterior is zero.  Draws come from ``rng``."""
    ndim = len(priors)
    mode = find_mode(log_prob, priors, rng, max(64, 2 * walkers, 16 * ndim), map_fn)
    scale = axis_scales(log_prob, mode, priors)
    pos = np.empty((walkers, ndim))
    todo = np.arange(walkers)
    shrink = 1.0
    for _ in range(60):
        trial = mode + shrink * scale * rng.standard_normal((len(todo), ndim))
        ok = np.isfinite(_eval(log_prob, trial, map_fn))
        pos[todo[ok]] = trial[ok]
        todo = todo[~ok]
        if not len(todo):
            return pos
        shrink *= 0.7   # near a wall of the support: draw closer to the mode
    pos[todo] = mode + 1e-9 * scale * rng.standard_normal((len(todo), ndim))
    return pos
