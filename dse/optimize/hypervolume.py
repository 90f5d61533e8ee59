"""Non-dominated sets and the hypervolume indicator (every objective minimised).

The hypervolume of a set of points is the measure of the region they
dominate, bounded by a reference point; larger is better.  Computed exactly
by slicing along the last objective (fine for the small fronts of a search:
O(n^(d-1)) for d objectives).  :func:`normalised_hypervolume` first maps each
objective onto [0, 1] between given ideal and nadir values and uses the
reference point 1.1 in every objective, so a front's hypervolume is
comparable with another's only when both use the same ideal and nadir.
"""

from __future__ import annotations

from typing import Sequence

__all__ = ["non_dominated", "hypervolume", "normalised_hypervolume", "REFERENCE"]

#: The reference point of the normalised hypervolume, in every objective.
REFERENCE = 1.1


def _dominates(a: Sequence[float], b: Sequence[float]) -> bool:
    """True when ``a`` is no worse than ``b`` in every objective and better in one."""
    return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))


def non_dominated(points: Sequence[Sequence[float]]) -> list[int]:
    """Indices of the non-dominated points (of equal points, the first), in input order."""
    out = []
    for i, p in enumerate(points):
        if any(_dominates(q, p) or (tuple(q) == tuple(p) and j < i)
               for j, q in enumerate(points) if j != i):
            continue
        out.append(i)
    return out


def hypervolume(points: Sequence[Sequence[float]], ref: Sequence[float]) -> float:
    """Exact hypervolume dominated by ``points`` and bounded by ``ref``."""
    pts = [tuple(p) for p in points if all(x < r for x, r in zip(p, ref))]
    if not pts:
        return 0.0
    d = len(ref)
    if d == 1:
        return ref[0] - min(p[0] for p in pts)
    if d == 2:
        pts.sort()
        area, best = 0.0, ref[1]
        for x, y in pts:
            if y < best:
                area += (ref[0] - x) * (best - y)
                best = y
        return area
    # Slice along the last objective.
    pts.sort(key=lambda p: p[-1])
    total = 0.0
    for k, p in enumerate(pts):
        upper = pts[k + 1][-1] if k + 1 < len(pts) else ref[-1]
        if upper > p[-1]:
            total += (upper - p[-1]) * hypervolume([q[:-1] for q in pts[:k + 1]], ref[:-1])
    return total


def normalised_hypervolume(points: Sequence[Sequence[float]], ideal: Sequence[float],
                           nadir: Sequence[float]) -> float:
    """Hypervolume after mapping [ideal, nadir] onto [0, 1] (reference 1.1 each)."""
    scaled = []
    for p in points:
        scaled.append(tuple((x - lo) / (hi - lo) if hi > lo else 0.0
                            for x, lo, hi in zip(p, ideal, nadir)))
    return hypervolume(scaled, [REFERENCE] * len(ideal))
