"""A sweep's points by cell over one or two axes, and the unit that limits a group of points.

A cell is one pair of levels: level i of axis ``a`` and level j of axis ``b``.
A continuous axis (more than :data:`~dse.report.data.results.CONTINUOUS_LEVELS`
values) is cut into at most :data:`MAX_BINS` equal-count bins, labelled with
the range of values they hold.  The heat maps (:mod:`dse.report.figures`) and
the sweep report's tables read the same cells, so a table and a map of the
same axes always agree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

from ...machine.timing import UNIT_ORDER
from ..text import fmt_num
from .results import Axis, SweepResults
from .sensitivity import bins_of

__all__ = ["Grid", "cell_grid", "bottleneck_of"]

#: Bins of a continuous axis at most.
MAX_BINS = 8


@dataclass(frozen=True)
class Grid:
    """Rows of points by cell: ``cells[(i, j)]`` for level i of ``a`` and j of ``b``.

    ``a_labels`` and ``b_labels`` name the levels (``("",)`` for a missing
    ``b``); ``cells`` holds only done points; ``failed`` is the set of cells
    whose points all failed (drawn hatched and marked ``failed``)."""
    a_labels: tuple[str, ...]
    b_labels: tuple[str, ...]
    cells: dict
    failed: frozenset


def _levels(axis: Axis, rows: list[dict]) -> tuple[list[int], tuple[str, ...]]:
    """The level index of each row along ``axis`` and the levels' labels; a
    continuous axis is cut into equal-count bins (empty ones dropped), labelled
    with the range of values they hold."""
    if not axis.continuous:
        return [axis.values.index(r[axis.key]) for r in rows], axis.labels
    vals = [float(r[axis.key]) for r in rows]
    bins = min(MAX_BINS, max(2, int(math.sqrt(len(vals)) / 2)))
    idx = bins_of(vals, bins)
    labels = []
    for k in range(max(idx) + 1):
        members = [v for v, i in zip(vals, idx) if i == k]
        labels.append(f"{fmt_num(min(members), 3)}–{fmt_num(max(members), 3)}"
                      if members else "")
    # Bins that ended up empty (ties) are dropped from the labels.
    used = sorted(set(idx))
    remap = {k: n for n, k in enumerate(used)}
    return [remap[i] for i in idx], tuple(labels[k] for k in used)


def cell_grid(results: SweepResults, a: Axis, b: Optional[Axis]) -> Grid:
    """Every row of ``results`` by (level of ``a``, level of ``b``); ``b`` None gives a
    single row of cells.  Returns the :class:`Grid`."""
    rows = results.rows
    ia, la = _levels(a, rows)
    if b is not None:
        ib, lb = _levels(b, rows)
    else:
        ib, lb = [0] * len(rows), ("",)
    cells: dict = {}
    failed = set()
    for r, i, j in zip(rows, ia, ib):
        if r["status"] == "done" and r["frame_time_s"] is not None:
            cells.setdefault((i, j), []).append(r)
        else:
            failed.add((i, j))
    return Grid(la, lb, cells, frozenset(failed - set(cells)))


def bottleneck_of(rows: Sequence[dict]) -> tuple[str, float]:
    """``(unit, share)``: the unit named in the ``bottleneck`` column of most of ``rows``
    (ties go to the upstream unit; ``"none"`` for a row without one) and the fraction of
    the rows it limits (0 for no rows)."""
    counts = {u: 0 for u in UNIT_ORDER}
    for r in rows:
        u = r.get("bottleneck") or "none"
        counts[u] = counts.get(u, 0) + 1
    best = max(counts, key=lambda u: (counts[u], -list(counts).index(u)))
    return best, counts[best] / max(1, len(rows))
