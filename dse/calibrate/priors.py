"""Priors of the free parameters, in the coordinates the sampler moves in.

The sampler works on ``u``: ``u = ln x`` for a log-uniform prior (so a
parameter spanning decades is explored evenly and its prior is flat in u),
``u = x`` otherwise.  Densities are in u (the log-uniform's 1/x and the
Jacobian x cancel).  All evaluations are plain ``math`` (a scipy.stats call
costs more than a whole analytic-tier frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..config.calibration import PriorCfg, log_normal_mass

__all__ = ["Prior", "prior_from_cfg"]

_LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)


@dataclass(frozen=True)
class Prior:
    """One parameter's prior (see :class:`dse.config.calibration.PriorCfg` for the rules):
    ``kind`` one of uniform, loguniform, normal, truncnormal; bounds and moments in the
    parameter's own unit (None where the family has none)."""
    kind: str
    low: Optional[float] = None
    high: Optional[float] = None
    mean: Optional[float] = None
    sd: Optional[float] = None

    # -- coordinates ------------------------------------------------------------------------
    @property
    def log_scale(self) -> bool:
        """True when the sampler moves in ln x."""
        return self.kind == "loguniform"

    def to_u(self, x: float) -> float:
        """Parameter value ``x`` to the sampler's coordinate (ln x for log-uniform)."""
        return math.log(x) if self.log_scale else float(x)

    def from_u(self, u: float) -> float:
        """The sampler's coordinate ``u`` to the parameter's value."""
        return math.exp(u) if self.log_scale else float(u)

    @property
    def bounds_u(self) -> tuple[float, float]:
        """Support in u (infinite where the prior is unbounded)."""
        lo = -math.inf if self.low is None else self.to_u(self.low)
        hi = math.inf if self.high is None else self.to_u(self.high)
        return lo, hi

    @property
    def scale_u(self) -> float:
        """A width of the prior in u: the support's width, or sd when narrower."""
        lo, hi = self.bounds_u
        width = hi - lo
        return min(width, self.sd) if self.sd is not None else width

    # -- density ----------------------------------------------------------------------------
    def logpdf_u(self, u: float) -> float:
        """log density of u; -inf outside the support."""
        lo, hi = self.bounds_u
        if not lo <= u <= hi:
            return -math.inf
        if self.kind in ("uniform", "loguniform"):
            return -math.log(hi - lo)
        z = (u - self.mean) / self.sd
        return -0.5 * z * z - self._log_norm

    def __post_init__(self) -> None:
        """Compute the Gaussian normalisation once (with the truncated mass)."""
        # The Gaussian normalisation (with the truncated mass) is computed once.
        norm = 0.0
        if self.sd is not None:
            norm = math.log(self.sd) + _LOG_SQRT_2PI
            if self.kind == "truncnormal":
                lo, hi = self.bounds_u
                norm += log_normal_mass((lo - self.mean) / self.sd, (hi - self.mean) / self.sd)
        object.__setattr__(self, "_log_norm", norm)

    # -- draws and summaries ----------------------------------------------------------------
    def ppf_u(self, p: np.ndarray) -> np.ndarray:
        """Quantile function in u (p in (0, 1))."""
        p = np.asarray(p, dtype=float)
        lo, hi = self.bounds_u
        if self.kind in ("uniform", "loguniform"):
            return lo + p * (hi - lo)
        if self.kind == "normal":
            from scipy.special import ndtri
            return self.mean + self.sd * ndtri(p)
        from scipy.stats import truncnorm
        a, b = (lo - self.mean) / self.sd, (hi - self.mean) / self.sd
        return np.asarray(truncnorm.ppf(p, a, b, loc=self.mean, scale=self.sd), dtype=float)

    def sample_u(self, rng: np.random.Generator, size: int) -> np.ndarray:
        """``size`` independent draws in u."""
        # Avoid p = 0 exactly: the quantile of a normal there is infinite.
        p = rng.uniform(np.finfo(float).tiny, 1.0, size)
        return self.ppf_u(p)

    @property
    def median(self) -> float:
        """The prior median, in the parameter's own unit."""
        return self.from_u(float(self.ppf_u(np.array([0.5]))[0]))

    def describe(self) -> str:
        """A short text such as ``uniform(10, 200)``."""
        if self.kind in ("uniform", "loguniform"):
            return f"{self.kind}({self.low:g}, {self.high:g})"
        if self.kind == "normal":
            return f"normal({self.mean:g}, sd {self.sd:g})"
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        return f"truncnormal({self.mean:g}, sd {self.sd:g}, [{lo}, {hi}])"

    def as_dict(self) -> dict:
        """JSON-safe description (the config's own keys)."""
        return {k: v for k, v in (("prior", self.kind), ("low", self.low), ("high", self.high),
                                  ("mean", self.mean), ("sd", self.sd)) if v is not None}


def prior_from_cfg(cfg: PriorCfg) -> Prior:
    """The prior a validated :class:`PriorCfg` describes."""
    return Prior(kind=cfg.prior, low=cfg.low, high=cfg.high, mean=cfg.mean, sd=cfg.sd)
