"""Observations, the Gaussian likelihood and the log-posterior the sampler calls.

Each observation y_i with uncertainty sigma_i (``sigma_rel`` is a fraction of
the measured value, so sigma_i is fixed, not a function of the parameters)
contributes

    log L_i = -(y_i - f_i(x))^2 / (2 sigma_i^2) - log(sigma_i sqrt(2 pi))

where f_i is the forward model's prediction.  A parameter vector that the
machine schema refuses (for instance a negative time under a normal prior)
has zero likelihood: the prior is, in effect, cut to the key's valid range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from .forward import Forward, Point
from .priors import Prior

__all__ = ["Observation", "GaussianLikelihood", "LogPosterior"]


@dataclass(frozen=True)
class Observation:
    """A point with its measured value and absolute uncertainty (in the quantity's unit)."""
    point: Point
    value: float
    sigma: float


class GaussianLikelihood:
    """Independent Gaussian errors on every observation."""

    def __init__(self, forward: Forward, observations: Sequence[Observation]) -> None:
        """The likelihood of ``observations``, predicted by ``forward``."""
        self.forward = forward
        self.observations = tuple(observations)
        self._points = tuple(o.point for o in self.observations)
        self._y = np.array([o.value for o in self.observations])
        self._sigma = np.array([o.sigma for o in self.observations])
        self._y_list = [float(v) for v in self._y]
        self._sigma_list = [float(v) for v in self._sigma]
        self._norm = float(np.sum(np.log(self._sigma)) + len(self._y) * 0.5 * math.log(2 * math.pi))

    def predictions(self, values: Sequence[float]) -> Optional[list[float]]:
        """Every observation's predicted value, or None when ``values`` are invalid."""
        return self.forward.predict_many(self._points, values)

    def __call__(self, values: Sequence[float]) -> float:
        """log L of parameter ``values`` (the keys' own units); -inf when they make
        an invalid machine or a prediction that is not finite."""
        pred = self.predictions(values)
        if pred is None:
            return -math.inf
        chi2 = 0.0
        for f, y, s in zip(pred, self._y_list, self._sigma_list):   # plain floats: faster
            r = (f - y) / s                                           # than numpy for a few
            chi2 += r * r
        return -0.5 * chi2 - self._norm if math.isfinite(chi2) else -math.inf


class LogPosterior:
    """log prior + log likelihood of a vector in the sampler's coordinates (u).

    Picklable, so that a process pool or a Dask cluster can evaluate it.
    """

    def __init__(self, priors: Sequence[Prior], likelihood: GaussianLikelihood) -> None:
        """The posterior of ``priors`` (one per parameter, in order) and ``likelihood``."""
        self.priors = tuple(priors)
        self.likelihood = likelihood

    def to_x(self, u: Sequence[float]) -> list[float]:
        """Sampler coordinates to parameter values (the keys' own units)."""
        return [p.from_u(float(v)) for p, v in zip(self.priors, u)]

    def log_prior(self, u: Sequence[float]) -> float:
        """Sum of the priors' log densities at ``u`` (-inf outside a support)."""
        return sum(p.logpdf_u(float(v)) for p, v in zip(self.priors, u))

    def __call__(self, u: Sequence[float]) -> float:
        """log prior + log likelihood at ``u``; -inf where either is."""
        lp = self.log_prior(u)
        if not math.isfinite(lp):
            return -math.inf
        return lp + self.likelihood(self.to_x(u))
