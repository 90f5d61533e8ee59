"""A response (frame time, PSNR, ...) against each swept axis: one panel per axis.

Every done point is a dot, coloured by the unit that limits it.  Where an
axis has few levels, a line joins the median over the other axes at each
level (one line per scene, and per level of the categorical axes, when there
are several: two populations are never pooled) and a light band spans
their minimum to maximum.  A sampled answer's interval is drawn on each dot
(and as a band along a line that has one point per level).  Frame time is in
ms with the paper's 25 ms and the 30 and 60 frames/s lines.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

from ...machine.timing import UNIT_ORDER
from ..data.results import Axis, SweepResults, is_number
from ._style import (
    UNIT_COLORS,
    axis_label,
    figure,
    finish,
    numeric_xaxis,
    reference_lines,
    set_scale,
    unit_label,
)

__all__ = ["response_figure"]

#: Axes drawn at most (one panel each).
MAX_PANELS = 9
#: Colours of the median lines, one per group (scene, categorical levels).
SCENE_COLORS = ("#1b1b1b", "#3366cc", "#b3541e", "#2e8b57", "#7b3294", "#8c6d31")


def response_values(results: SweepResults, metric: str) -> tuple[list[dict], list[float]]:
    """(rows, values) of the done points with a finite value; frame time in ms."""
    rows, ys = [], []
    scale = 1e3 if metric == "frame_time_s" else 1.0
    for r in results.done:
        v = r.get(metric)
        if is_number(v) and math.isfinite(v):
            rows.append(r)
            ys.append(float(v) * scale)
    return rows, ys


def _x(axis: Axis, row: dict) -> float:
    """Where ``row`` sits along ``axis`` (its value, or its category's index)."""
    return axis.position(row[axis.key])


def _median(vals: list[float]) -> float:
    """The median of ``vals`` (the mean of the middle two for an even count)."""
    s = sorted(vals)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def _group(r: dict, axis: Axis, scene_axis: Optional[Axis], split: Sequence[Axis]) -> str:
    """Which median line a point belongs to: its scene, and its levels of the categorical
    axes other than the panel's own (two populations are never pooled into one median)."""
    parts = [r["scene"]] if (scene_axis is not None and axis.key != "scene") else []
    parts += [f"{a.key} = {a.label_of(r[a.key])}" for a in split
              if a.key != axis.key and r.get(a.key) in a.values]
    return ", ".join(parts)


def _panel(ax, results: SweepResults, axis: Axis, rows: list[dict], ys: list[float],
           metric: str, scene_axis: Optional[Axis], split: Sequence[Axis] = ()) -> None:
    """Draw one axis's panel on ``ax``: every point a dot (coloured by its bottleneck
    for frame time), its sampled interval when it has one, and per group of
    :func:`_group` the median at each level with its min-max band (a mark per
    category on a categorical axis)."""
    xs = [_x(axis, r) for r in rows]
    frame = metric == "frame_time_s"
    units = [r.get("bottleneck") or "none" for r in rows]
    # The limiting unit says something about time, not about an image metric.
    colors = [UNIT_COLORS.get(u, "#999999") if frame else "#4c72b0" for u in units]
    if frame and results.has_interval:
        lo = [r.get("ci_low_s") for r in rows]
        hi = [r.get("ci_high_s") for r in rows]
        for x, y, a, b, c in zip(xs, ys, lo, hi, colors):
            if a is not None and b is not None:
                ax.plot([x, x], [a * 1e3, b * 1e3], color=c, linewidth=1.6, alpha=0.8,
                        zorder=3)
    ax.scatter(xs, ys, s=14 if len(rows) < 400 else 6, c=colors, alpha=0.75,
               edgecolors="none", zorder=4)
    if not axis.continuous:
        groups: dict = {}
        for r, x, y in zip(rows, xs, ys):
            g = _group(r, axis, scene_axis, split)
            groups.setdefault(g, {}).setdefault(x, []).append((y, r))
        for gi, (g, by_x) in enumerate(groups.items()):
            lx = sorted(by_x)
            med = [_median([y for y, _ in by_x[x]]) for x in lx]
            lo = [min(y for y, _ in by_x[x]) for x in lx]
            hi = [max(y for y, _ in by_x[x]) for x in lx]
            color = SCENE_COLORS[gi % len(SCENE_COLORS)]
            label = f"median, {g}" if g else "median over the other axes"
            if axis.kind == "categorical":
                # Categories have no order between them: a median mark per category only.
                ax.scatter(lx, med, marker="_", s=420, linewidths=1.6, color=color,
                           label=label, zorder=5)
                continue
            if any(h > lw for h, lw in zip(hi, lo)):
                ax.fill_between(lx, lo, hi, color=color, alpha=0.08, linewidth=0, zorder=2)
            elif frame and results.has_interval:
                # One point per level: the band is the sampled interval itself.
                cl = [by_x[x][0][1].get("ci_low_s") for x in lx]
                ch = [by_x[x][0][1].get("ci_high_s") for x in lx]
                if all(v is not None for v in cl + ch):
                    ax.fill_between(lx, [v * 1e3 for v in cl], [v * 1e3 for v in ch],
                                    color=color, alpha=0.18, linewidth=0, zorder=2,
                                    label="99 % interval (sampled)" if gi == 0 else None)
            if len(lx) > 1:
                ax.plot(lx, med, color=color, linewidth=1.3, marker="o", markersize=2.5,
                        label=label, zorder=5)
    if axis.kind == "categorical":
        ax.set_xticks(range(len(axis.values)))
        rot = 30 if sum(len(lb) for lb in axis.labels) > 40 else 0
        ax.set_xticklabels(axis.labels, rotation=rot, ha="right" if rot else "center")
        ax.set_xlim(-0.5, len(axis.values) - 0.5)
    else:
        numeric_xaxis(ax, axis)
    ax.set_xlabel(axis_label(axis.key))


def response_figure(results: SweepResults, metric: str, axes: Sequence[Axis], name: str,
                    caption: str, fmt: str = "png", ylabel: Optional[str] = None):
    """``metric`` (a result column; frame time drawn in ms, on a log scale when it
    spans a factor 8, with the reference lines) against each of ``axes`` (at most
    :data:`MAX_PANELS`, in the given order), one panel each, over the done points of
    ``results``; the categorical axes split the median lines when they have at most
    :data:`~dse.report.data.workloads.MAX_STRATA` level combinations.  Returns the
    Figure ``name.fmt`` (a note added to ``caption`` when the reference lines were
    left out), or None without a finite value or an axis."""
    rows, ys = response_values(results, metric)
    axes = list(axes)[:MAX_PANELS]
    if not rows or not axes:
        return None
    frame = metric == "frame_time_s"
    scene_axis = next((a for a in results.axes if a.key == "scene"), None)
    from ..data.workloads import MAX_STRATA, split_axes
    split = split_axes(results.axes)
    if math.prod(len(a.values) for a in split) > MAX_STRATA:
        split = []
    cols = 1 if len(axes) == 1 else (2 if len(axes) <= 4 else 3)
    nrows = -(-len(axes) // cols)
    width = 6.8 if cols == 1 else 10.0
    with figure(width, 3.0 * nrows + 0.9) as fig:
        grid = fig.subplots(nrows, cols, squeeze=False)
        note = None
        for i, axis in enumerate(axes):
            ax = grid[i // cols][i % cols]
            _panel(ax, results, axis, rows, ys, metric, scene_axis, split)
            if frame:
                set_scale(ax, "y", ys)
                note = reference_lines(ax, ys) or note
            if i % cols == 0:
                ax.set_ylabel(ylabel or ("frame time (ms)" if frame else axis_label(metric)))
        for j in range(len(axes), nrows * cols):
            grid[j // cols][j % cols].set_visible(False)
        from matplotlib.lines import Line2D
        handles, labels = [], []
        seen = {}
        for ax in fig.axes:
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if lab not in seen:
                    seen[lab] = h
        present = [u for u in UNIT_ORDER if frame and any(r.get("bottleneck") == u
                                                          for r in rows)]
        for u in present:
            handles.append(Line2D([], [], marker="o", linestyle="none",
                                  color=UNIT_COLORS[u], markersize=5))
            labels.append(f"limited by {unit_label(u)}")
        handles += list(seen.values())
        labels += list(seen)
        ncol = min(len(handles), 4) or 1
        legend_rows = -(-len(handles) // ncol)
        bottom = min(0.35, (0.28 + 0.2 * legend_rows) / (3.0 * nrows + 0.9))
        fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False,
                   bbox_to_anchor=(0.5, 0.0))
        fig.tight_layout(rect=(0, bottom, 1, 1))
        return finish(fig, name, caption + (f" ({note}.)" if note else ""), fmt,
                      alt=f"{axis_label(metric)} against {', '.join(a.key for a in axes)}")
