"""Posterior summaries: quantiles of samples, per parameter or per predicted quantity."""

from __future__ import annotations

import numpy as np

__all__ = ["QUANTILES", "quantile_summary", "kept_samples"]

#: name -> probability; the 90 % (q05-q95), 68 % (q16-q84) and 95 % (q025-q975) intervals.
QUANTILES = {"q025": 0.025, "q05": 0.05, "q16": 0.16, "median": 0.5, "q84": 0.84,
             "q95": 0.95, "q975": 0.975}


def kept_samples(chain: np.ndarray, burn: int, thin: int) -> np.ndarray:
    """(n, ndim) samples from a (steps, walkers, ndim) chain after burn-in, every thin-th step."""
    kept = chain[burn::thin]
    return kept.reshape(-1, chain.shape[-1])


def quantile_summary(samples: np.ndarray) -> dict[str, float]:
    """median, q025 ... q975, mean and sd of 1-D samples."""
    s = np.asarray(samples, dtype=float)
    qs = np.quantile(s, list(QUANTILES.values()))
    out = {name: float(q) for name, q in zip(QUANTILES, qs)}
    out["mean"] = float(s.mean())
    out["sd"] = float(s.std(ddof=1)) if s.size > 1 else 0.0
    return out
