"""Posterior-predictive quantities: posterior draws pushed through the forward model.

The bands are credible intervals of the *model's* quantity (what the machine
would do), not of a new noisy measurement; a published value is marked as
inside or outside the 90 % and 95 % bands.  The draws are evenly spaced over
the kept samples, so no random numbers are used.
"""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from .forward import Forward, Point
from .summary import quantile_summary

__all__ = ["draw_indices", "predictive_bands", "observation_fit"]


def draw_indices(n_samples: int, draws: int) -> np.ndarray:
    """``min(draws, n_samples)`` indices spread evenly over ``n_samples`` samples."""
    k = min(draws, n_samples)
    return np.unique(np.round(np.linspace(0, n_samples - 1, k)).astype(np.int64))


def _values(forward: Forward, points: Sequence[Point], samples_x: np.ndarray) -> np.ndarray:
    """(draws, points) predicted values; NaN where a draw makes an invalid machine."""
    out = np.full((len(samples_x), len(points)), np.nan)
    for i, row in enumerate(samples_x):
        shared: dict[int, object] = {}        # points on one machine share its timing
        for j, point in enumerate(points):
            key = id(point.config)
            if key not in shared:
                shared[key] = forward.prepare(point.config, row)
            if shared[key] is not None:       # an invalid machine blanks its points only
                out[i, j] = forward.evaluate(point, shared[key])
    return out


def predictive_bands(forward: Forward, points: Sequence[Point], samples_x: np.ndarray,
                     published: Sequence[Optional[float]] = ()) -> list[dict]:
    """One dict per point of ``points``: label, where, quantity (and unit), the median
    and quantiles (:func:`dse.calibrate.summary.quantile_summary`) of the point's quantity
    over the posterior draws ``samples_x`` (draws x parameters, the keys' units), the
    number of draws that gave a valid machine and, with a ``published`` value, whether
    it lies in the 90 % and 95 % bands."""
    published = list(published) + [None] * (len(points) - len(published))
    values = _values(forward, points, samples_x)
    out = []
    for j, (point, pub) in enumerate(zip(points, published)):
        v = values[:, j]
        v = v[np.isfinite(v)]
        row = {"label": point.label, "where": point.where, "quantity": point.quantity}
        if point.unit:
            row["unit"] = point.unit
        row.update(quantile_summary(v) if v.size else {})
        row["draws"] = int(v.size)
        if pub is not None:
            row["published"] = float(pub)
            if v.size:
                row["published_in_90"] = bool(row["q05"] <= pub <= row["q95"])
                row["published_in_95"] = bool(row["q025"] <= pub <= row["q975"])
        out.append(row)
    return out


def observation_fit(forward: Forward, observations, samples_x: np.ndarray) -> list[dict]:
    """:func:`predictive_bands` of each observation (``observations``: the likelihood's),
    with its observed value, sigma and z = (observed - median) / sigma."""
    rows = predictive_bands(forward, [o.point for o in observations], samples_x)
    for row, obs in zip(rows, observations):
        row["observed"] = obs.value
        row["sigma"] = obs.sigma
        if "median" in row:
            row["z"] = (obs.value - row["median"]) / obs.sigma
    return rows
