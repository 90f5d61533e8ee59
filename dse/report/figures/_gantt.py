"""The pipeline Gantt chart: what each unit does with each ray, in time.

One row per unit (RDP at the top, SP at the bottom), one coloured bar per
ray: solid while the unit serves it (its busy time per ray), light while the
ray travels the rest of a pipelined unit's latency (a pipelined unit holds
several rays at once, drawn in lanes), hatched grey while a finished ray
waits for room in the next FIFO.  Grey before an RDP bar: the culled pixels
the RDP tested before that ray.  Gaps between rows are time in FIFOs.
"""

from __future__ import annotations

from typing import Optional, Sequence

from ..data.timeline import Window
from ._style import UNIT_COLORS, figure, finish, unit_label

__all__ = ["gantt_figure"]

#: Colours of the rays, in turn (a window's rays are told apart by colour and number).
RAY_COLORS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860",
              "#da8bc3", "#8c8c8c", "#ccb974", "#64b5cd")


def _bar(ax, x0: float, width: float, y: float, h: float, **kw) -> None:
    """One horizontal bar from ``x0`` of ``width`` ns at height ``y``; nothing when empty."""
    if width > 0:
        ax.broken_barh([(x0, width)], (y, h), **kw)


def _panel(ax, w: Window, title: str) -> None:
    """Draw one traced window on ``ax``: a row per unit, a bar per ray (its busy time
    solid, the rest of a pipelined unit's latency light, in lanes, the wait for room
    in the next FIFO hatched), grey before an RDP bar for the culled pixels tested
    before it; times in ns from the first ray's own RDP test."""
    t0 = int(w.units[0].enter_ps[0])     # the first ray's own pixel test
    rows = len(w.units)
    span_end = max((int(u.leave_ps[-1]) - t0) / 1e3 for u in w.units)
    left = -0.04 * span_end
    for row, u in enumerate(w.units):
        y = rows - 1 - row
        lanes = max(1, min(8, -(-u.latency_ps // u.interval_ps) if u.interval_ps else 1))
        for k in range(w.count):
            e = (int(u.enter_ps[k]) - t0) / 1e3
            leave = (int(u.leave_ps[k]) - t0) / 1e3
            serve = min(u.interval_ps / 1e3, leave - e)
            lat_end = min(e + u.latency_ps / 1e3, leave)
            color = RAY_COLORS[k % len(RAY_COLORS)]
            if row == 0 and w.test_ps and w.culled_before[k] > 0:
                c0 = max(left, e - w.culled_before[k] * w.test_ps / 1e3)
                _bar(ax, c0, e - c0, y - 0.4, 0.8, facecolors="#d9d9d9", edgecolors="#bdbdbd",
                     linewidth=0.4)
            if lanes == 1:
                # One ray at a time: serving, then (maybe) waiting, on one bar.
                _bar(ax, e, serve, y - 0.4, 0.8, facecolors=color, edgecolors="white",
                     linewidth=0.5)
                _bar(ax, e + serve, leave - e - serve, y - 0.4, 0.8, facecolors="white",
                     edgecolors="#7f7f7f", hatch="////", linewidth=0.4)
                top, hgt = y - 0.4, 0.8
            else:
                # Pipelined: the input stage serves one ray at a time (upper bar); the
                # rays in flight inside are drawn in lanes below it.
                _bar(ax, e, serve, y + 0.05, 0.35, facecolors=color, edgecolors="white",
                     linewidth=0.5)
                lane_h = 0.45 / lanes
                yl = y - 0.4 + (k % lanes) * lane_h
                _bar(ax, e + serve, lat_end - e - serve, yl, lane_h * 0.85, facecolors=color,
                     alpha=0.6, edgecolors="none")
                wait_from = max(e + serve, lat_end)
                _bar(ax, wait_from, leave - wait_from, yl, lane_h * 0.85, facecolors="white",
                     edgecolors="#7f7f7f", hatch="////", linewidth=0.3)
                top, hgt = y + 0.05, 0.35
            if serve > 0:
                ax.text(e + serve / 2, top + hgt / 2, str(k), ha="center", va="center",
                        fontsize=6, color="white", clip_on=True)
    ax.set_yticks(range(rows))
    ax.set_yticklabels([unit_label(u.name) for u in reversed(w.units)])
    for lab, u in zip(ax.get_yticklabels(), reversed(w.units)):
        lab.set_color(UNIT_COLORS.get(u.name, "#333333"))
        lab.set_fontweight("bold")
    ax.set_ylim(-0.6, rows - 0.4)
    ax.set_xlim(left, span_end * 1.01 if span_end > 0 else 1)
    ax.set_xlabel("time from the first ray's own RDP test (ns)")
    ax.set_title(title, loc="left")
    ax.grid(axis="y", visible=False)


def gantt_figure(windows: Sequence[tuple[Window, str]], name: str, caption: str,
                 fmt: str = "png", legend_note: Optional[str] = None):
    """Stacked Gantt panels, one per ``(window, title)`` of ``windows``
    (:class:`dse.report.data.timeline.Window`), with one legend for all.  Returns the
    Figure ``name.fmt`` with ``caption``; ``legend_note`` is added to its alt text."""
    from matplotlib.patches import Patch
    with figure(10.0, 2.5 * len(windows) + 0.7) as fig:
        axes = fig.subplots(len(windows), 1, squeeze=False)[:, 0]
        for ax, (w, title) in zip(axes, windows):
            _panel(ax, w, title)
        handles = [Patch(facecolor=RAY_COLORS[0], label="serving the ray (busy)"),
                   Patch(facecolor=RAY_COLORS[0], alpha=0.6,
                         label="in the unit's pipeline (rest of its latency)"),
                   Patch(facecolor="white", edgecolor="#7f7f7f", hatch="////",
                         label="done, waiting for room in the next FIFO"),
                   Patch(facecolor="#d9d9d9", edgecolor="#bdbdbd",
                         label="RDP testing culled pixels")]
        fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False,
                   bbox_to_anchor=(0.5, 0.0))
        fig.tight_layout(rect=(0, 0.06 if len(windows) > 1 else 0.1, 1, 1))
        return finish(fig, name, caption, fmt,
                      alt="pipeline Gantt chart" + (f" ({legend_note})" if legend_note else ""))
