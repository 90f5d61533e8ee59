"""Which swept parameters move frame time most, from the stored points alone.

Two measures per axis, both on ln T (T the frame time, so effects are relative):

* **Variance share** (first-order sensitivity index): Var(E[ln T | axis]) /
  Var(ln T), the part of the spread of ln T explained by the axis alone.
  The conditional means are taken over the axis's levels; a continuous axis
  (a Latin hypercube's) is cut into equal-count bins.  Categorical axes
  (scene, culling, interpolation) get one too.
* **Elasticity** d ln T / d ln x of a numeric axis: on a grid, from every
  pair of points that differ only in that axis, at neighbouring levels
  (median, and the range over the pairs: 0 where another unit limits, 1 where
  T is proportional to x); without such pairs (sampled designs), the
  coefficient of ln x in a least-squares fit of ln T on the logs of the
  numeric axes and indicators of the categorical ones.

Axes are ranked by variance share, then by the size of the elasticity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from .results import Axis

__all__ = ["Sensitivity", "sensitivities", "bins_of"]


@dataclass(frozen=True)
class Sensitivity:
    """The sensitivity of the response to one axis (``key``): its ``variance_share``
    (0 to 1), its ``elasticity`` d ln T / d ln x with the range over the pairs
    (``elasticity_low``, ``elasticity_high``), and the ``method`` it came from:
    "pairs (k)", "regression" or "" (none: a categorical axis, or no fit)."""
    key: str
    variance_share: float
    elasticity: Optional[float]          # median over pairs, or the regression coefficient
    elasticity_low: Optional[float]
    elasticity_high: Optional[float]
    method: str                          # 'pairs (k)' | 'regression' | '' (none)


def bins_of(values: Sequence[float], bins: int) -> list[int]:
    """The equal-count bin (0 ... ``bins`` - 1) of each of ``values``, by rank; equal
    values share the bin of their first occurrence, so a bin may end up empty."""
    order = sorted(range(len(values)), key=lambda i: (values[i], i))
    out = [0] * len(values)
    n = len(values)
    for rank, i in enumerate(order):
        out[i] = min(bins - 1, rank * bins // n)
    # Equal values must share a bin: give each the bin of its first occurrence.
    first: dict = {}
    for i in order:
        first.setdefault(values[i], out[i])
        out[i] = first[values[i]]
    return out


def _levels(axis: Axis, rows: list[dict]) -> list:
    """The level of each row along ``axis``: its value, or its equal-count bin on a continuous
    axis."""
    if axis.continuous:
        vals = [float(r[axis.key]) for r in rows]
        return bins_of(vals, max(2, min(10, int(math.sqrt(len(vals))))))
    return [r[axis.key] for r in rows]


def _variance_share(y: np.ndarray, levels: list) -> float:
    """Var(E[y | level]) / Var(y), at most 1; 0 when y does not vary."""
    var = float(np.var(y))
    if var <= 0:
        return 0.0
    groups: dict = {}
    for v, lev in zip(y, levels):
        groups.setdefault(repr(lev), []).append(v)
    mean = float(np.mean(y))
    between = sum(len(g) * (float(np.mean(g)) - mean) ** 2 for g in groups.values()) / len(y)
    return min(1.0, between / var)


def _pair_elasticities(axis: Axis, axes: list[Axis], rows: list[dict], y: np.ndarray
                       ) -> list[float]:
    """(y2 - y1) / (ln x2 - ln x1) for every pair of rows that differ only in ``axis``,
    at neighbouring levels of it (``y`` is ln T of each row)."""
    others = [a.key for a in axes if a.key != axis.key]
    level = {v: i for i, v in enumerate(axis.values)}
    cells: dict = {}
    for r, ly in zip(rows, y):
        key = tuple(repr(r.get(k)) for k in others)
        cells.setdefault(key, {})[level[r[axis.key]]] = (float(r[axis.key]), float(ly))
    out = []
    for cell in cells.values():
        for i in sorted(cell):
            if i + 1 in cell:
                (x1, y1), (x2, y2) = cell[i], cell[i + 1]
                if x1 > 0 and x2 > 0 and x1 != x2:
                    out.append((y2 - y1) / (math.log(x2) - math.log(x1)))
    return out


def _regression(axes: list[Axis], rows: list[dict], y: np.ndarray) -> dict[str, float]:
    """The coefficients of ln x of each numeric axis (with positive values) in a
    least-squares fit of ``y`` on those logs and indicators of the categorical
    axes' levels; empty when there are no more rows than unknowns."""
    cols, names = [np.ones(len(rows))], []
    for a in axes:
        if a.kind == "numeric":
            x = np.array([float(r[a.key]) for r in rows])
            if np.all(x > 0):
                cols.append(np.log(x))
                names.append(a.key)
        else:
            for v in a.values[1:]:
                cols.append(np.array([1.0 if r[a.key] == v else 0.0 for r in rows]))
                names.append(None)
    X = np.column_stack(cols)
    if X.shape[0] <= X.shape[1]:
        return {}
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    return {k: float(c) for k, c in zip(names, coef[1:]) if k is not None}


def sensitivities(axes: list[Axis], rows: list[dict], response: str = "frame_time_s"
                  ) -> list[Sensitivity]:
    """The :class:`Sensitivity` of ``response`` (a positive column; the rows without
    one are left out) to each of ``axes`` over ``rows``, ranked by variance share,
    then by the size of the elasticity, then by key.  Empty with fewer than two
    rows or no axis."""
    rows = [r for r in rows if isinstance(r.get(response), (int, float))
            and r[response] > 0]
    if len(rows) < 2 or not axes:
        return []
    y = np.log(np.array([float(r[response]) for r in rows]))
    regression: Optional[dict] = None
    out = []
    for a in axes:
        share = _variance_share(y, _levels(a, rows))
        e = lo = hi = None
        method = ""
        if a.kind == "numeric":
            pairs = _pair_elasticities(a, axes, rows, y)
            if pairs:
                pairs.sort()
                e, lo, hi = float(np.median(pairs)), pairs[0], pairs[-1]
                method = f"pairs ({len(pairs)})"
            else:
                if regression is None:
                    regression = _regression(axes, rows, y)
                if a.key in regression:
                    e, method = regression[a.key], "regression"
        out.append(Sensitivity(a.key, share, e, lo, hi, method))
    out.sort(key=lambda s: (-round(s.variance_share, 12), -abs(s.elasticity or 0.0), s.key))
    return out
