"""Cost against speed: each cost measure against frame time, the Pareto front marked.

A point's cost is the model's (:func:`dse.report.data.cost.point_cost`); the
front in each measure is the optimizer's non-dominated set over (frame time,
that measure), both minimised (:func:`dse.report.data.cost.speed_cost_front`).
Both axes go logarithmic when their values span a factor 8."""

from __future__ import annotations

from typing import Sequence

from ...machine.timing import UNIT_ORDER
from ..data.cost import speed_cost_front
from ._style import UNIT_COLORS, axis_label, figure, finish, reference_lines, set_scale, unit_label

__all__ = ["cost_figure"]


def cost_figure(times_ms: Sequence[float], costs: dict[str, Sequence[float]],
                labels: dict[str, str], units: Sequence[str], name: str, caption: str,
                fmt: str = "png"):
    """One panel per cost measure that varies: the measure (memory in MiB) against
    frame time, each point coloured by the unit that limits it, the Pareto front
    (:func:`~dse.report.data.cost.speed_cost_front`) circled and joined by a step
    line, the 25 ms / 30 / 60 frames/s lines vertical.

    ``times_ms`` are the points' frame times (ms); ``costs`` maps a measure to one
    value per point; ``labels`` names the measures (axis label otherwise);
    ``units`` is each point's bottleneck.  Returns the Figure ``name.fmt``, or None
    when no measure varies or there is no point."""
    measures = [k for k, v in costs.items() if len(set(v)) > 1]
    if not measures or not times_ms:
        return None
    cols = min(2, len(measures))
    nrows = -(-len(measures) // cols)
    with figure(5.2 * cols, 3.3 * nrows + 0.6) as fig:
        axs = fig.subplots(nrows, cols, squeeze=False)
        for k, key in enumerate(measures):
            ax = axs[k // cols][k % cols]
            c = [float(v) for v in costs[key]]
            if key == "memory_bytes":
                c = [v / 2 ** 20 for v in c]
            colors = [UNIT_COLORS.get(u or "none", "#999999") for u in units]
            ax.scatter(times_ms, c, s=12, c=colors, alpha=0.6, edgecolors="none", zorder=3)
            front = speed_cost_front(times_ms, c)
            fx = [times_ms[i] for i in front]
            fy = [c[i] for i in front]
            ax.step(fx, fy, where="post", color="black", linewidth=1.1, zorder=4,
                    label="Pareto front")
            ax.scatter(fx, fy, s=34, facecolors="none", edgecolors="black", linewidths=1.1,
                       zorder=5)
            set_scale(ax, "x", times_ms)
            set_scale(ax, "y", c)
            reference_lines(ax, times_ms, horizontal=False)
            ax.set_xlabel("frame time (ms)")
            ax.set_ylabel(labels.get(key, axis_label(key)))
        for k in range(len(measures), nrows * cols):
            axs[k // cols][k % cols].set_visible(False)
        from matplotlib.lines import Line2D
        handles, names = axs[0][0].get_legend_handles_labels()
        for u in UNIT_ORDER:
            if u in units:
                handles.append(Line2D([], [], marker="o", linestyle="none",
                                      color=UNIT_COLORS[u], markersize=5))
                names.append(f"limited by {unit_label(u)}")
        ncol = min(5 if cols > 1 else 3, len(handles))     # one panel: a narrower legend
        fig.legend(handles, names, loc="lower center", ncol=ncol, frameon=False)
        legend_rows = -(-len(handles) // ncol)
        bottom = (0.05 if nrows == 1 else 0.03) * (legend_rows + 0.6)
        fig.tight_layout(rect=(0, bottom, 1, 1))
        return finish(fig, name, caption, fmt, alt="cost against frame time")
