"""The Pareto front of design points: none faster without costing more.

Both objectives are minimised (frame time, and one cost measure).  A point is
on the front when no other point is at least as good in both and better in
one.  Ties (equal in both) keep the first point in the given order, so the
front is deterministic.
"""

from __future__ import annotations

from typing import Sequence

__all__ = ["pareto_front"]


def pareto_front(times: Sequence[float], costs: Sequence[float]) -> list[int]:
    """Indices of the non-dominated points, by increasing time (then cost)."""
    order = sorted(range(len(times)), key=lambda i: (times[i], costs[i], i))
    front: list[int] = []
    best = float("inf")
    for i in order:
        # Sorted by time: a point joins the front iff it is cheaper than every faster one.
        if costs[i] < best:
            front.append(i)
            best = costs[i]
    return front
