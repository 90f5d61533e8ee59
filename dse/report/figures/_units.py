"""Per-unit utilisation over a sweep's points: its spread, and its median along an axis.

Utilisation is the fraction of the frame a unit spends serving rays (the
stored ``utilization_<unit>`` columns, drawn in %); units are drawn upstream
first in their colours (:data:`~dse.report.figures.UNIT_COLORS`).  On a
categorical axis the medians are marks only, with no line between categories."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ...machine.timing import UNIT_ORDER
from ..data.results import Axis, SweepResults
from ._style import UNIT_COLORS, axis_label, figure, finish, numeric_xaxis, unit_label

__all__ = ["utilisation_figure"]


def utilisation_figure(results: SweepResults, axis: Optional[Axis], name: str, caption: str,
                       fmt: str = "png"):
    """Per-unit utilisation of the done points of ``results``: a box plot of each unit's
    utilisation over all points (box: quartiles, whiskers: range) and, when ``axis``
    is given, each unit's median at each level of that axis (dots over a continuous
    one).  Returns the Figure ``name.fmt`` with ``caption``, or None when no point
    has a utilisation column."""
    rows = results.done
    units = [u for u in UNIT_ORDER if any(r.get(f"utilization_{u}") is not None for r in rows)]
    if not rows or not units:
        return None
    with figure(10.0 if axis is not None else 5.5, 3.4) as fig:
        axs = fig.subplots(1, 2 if axis is not None else 1, squeeze=False)[0]
        ax = axs[0]
        data = [[float(r[f"utilization_{u}"]) * 100 for r in rows
                 if r.get(f"utilization_{u}") is not None] for u in units]
        bp = ax.boxplot(data, patch_artist=True, widths=0.55, whis=(0, 100))
        for patch, u in zip(bp["boxes"], units):
            patch.set_facecolor(UNIT_COLORS[u])
            patch.set_alpha(0.75)
        for med in bp["medians"]:
            med.set_color("black")
        ax.set_xticks(range(1, len(units) + 1))
        ax.set_xticklabels([unit_label(u) for u in units])
        ax.set_ylabel("utilisation (% of the frame busy)")
        ax.set_ylim(0, 105)
        ax.set_title(f"over all {len(rows)} points (box: quartiles, whiskers: range)",
                     loc="left")
        if axis is not None:
            ax = axs[1]
            xs = sorted({axis.position(r[axis.key]) for r in rows}) if not axis.continuous \
                else None
            for u in units:
                if xs is not None:
                    med = []
                    for x in xs:
                        vals = sorted(float(r[f"utilization_{u}"]) * 100 for r in rows
                                      if axis.position(r[axis.key]) == x
                                      and r.get(f"utilization_{u}") is not None)
                        med.append(vals[len(vals) // 2] if vals else np.nan)
                    # Categories are not ordered: marks only, no joining line.
                    ax.plot(xs, med, marker="o" if axis.kind == "numeric" else "_",
                            markersize=3 if axis.kind == "numeric" else 16,
                            markeredgewidth=1 if axis.kind == "numeric" else 2,
                            linestyle="-" if axis.kind == "numeric" else "none",
                            color=UNIT_COLORS[u], label=unit_label(u))
                else:
                    ax.scatter([axis.position(r[axis.key]) for r in rows],
                               [float(r[f"utilization_{u}"]) * 100 for r in rows],
                               s=5, color=UNIT_COLORS[u], alpha=0.6, label=unit_label(u))
            if axis.kind == "categorical":
                ax.set_xticks(range(len(axis.values)))
                ax.set_xticklabels(axis.labels)
            else:
                numeric_xaxis(ax, axis)
            ax.set_xlabel(axis_label(axis.key))
            ax.set_ylabel("utilisation (%)")
            ax.set_ylim(0, 105)
            ax.set_title("median over the other axes" if len(results.axes) > 1 else
                         "along the axis", loc="left")
            ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="utilisation per unit")
