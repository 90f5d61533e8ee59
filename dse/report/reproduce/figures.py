"""Figures only the reproduction report draws (``dse reproduce``).

* :func:`headline_figure`: the paper's 25 ms beside the exact product and the
  event model's frames;
* :func:`bars_figure`: grouped bars (culling on and off per scene, the
  interpolation models);
* :func:`cycle_lines_figure`: frame time against memory cycle, one line per n;
* :func:`tornado_figure`: what halving and doubling each assumed value moves.

All draw frame times in ms beside the reference lines of
:data:`dse.report.figures.REFERENCE_LINES_MS`, in the report's style."""

from __future__ import annotations

from typing import Sequence

from ...machine.timing import UNIT_ORDER
from ..figures import REFERENCE_LINES_MS, UNIT_COLORS, figure, finish, reference_lines, unit_label

__all__ = ["headline_figure", "bars_figure", "cycle_lines_figure", "tornado_figure"]


def headline_figure(bars: Sequence[tuple[str, float, str]], name: str, caption: str,
                    fmt: str = "png"):
    """Horizontal bars, one per ``(label, ms, colour)`` of ``bars``, each with its value
    written at its end, and the 25 ms / 30 / 60 frames/s lines.  Returns the Figure
    ``name.fmt``."""
    with figure(8.0, 0.55 * len(bars) + 1.3) as fig:
        ax = fig.subplots()
        ys = list(range(len(bars)))[::-1]
        ax.barh(ys, [b[1] for b in bars], color=[b[2] for b in bars], height=0.6)
        for y, (_, v, _) in zip(ys, bars):
            ax.text(v + 0.3, y, f"{v:.6f} ms", va="center", fontsize=8)
        ax.set_yticks(ys)
        ax.set_yticklabels([b[0] for b in bars])
        top = max(b[1] for b in bars)
        ax.set_xlim(0, max(top * 1.3, 36))
        for ms, label, color, style in REFERENCE_LINES_MS:
            ax.axvline(ms, color=color, linestyle=style, linewidth=1.0, label=label)
        ax.set_xlabel("frame time (ms)")
        ax.grid(axis="y", visible=False)
        ax.legend(loc="lower right", frameon=True, framealpha=0.9)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="the headline frame times")


def bars_figure(groups: Sequence[str], series: Sequence[tuple[str, Sequence[float], str]],
                name: str, caption: str, fmt: str = "png", xlabel: str = "frame time (ms)"):
    """Grouped horizontal bars: one group per label of ``groups``, one bar per ``(label,
    values in ms, colour)`` of ``series``, each value written at its bar's end, and
    the reference lines.  Returns the Figure ``name.fmt``."""
    k = len(series)
    with figure(8.5, 0.3 * k * len(groups) + 0.35 * len(groups) + 1.4) as fig:
        ax = fig.subplots()
        h = 0.8 / k
        for s, (label, vals, color) in enumerate(series):
            ys = [len(groups) - 1 - g + 0.4 - (s + 0.5) * h for g in range(len(groups))]
            ax.barh(ys, vals, height=h * 0.92, color=color, label=label)
            for y, v in zip(ys, vals):
                ax.text(v + 0.3, y, f"{v:.3f}", va="center", fontsize=7)
        ax.set_yticks([len(groups) - 1 - g for g in range(len(groups))])
        ax.set_yticklabels(groups)
        top = max(v for _, vals, _ in series for v in vals)
        ax.set_xlim(0, max(top * 1.18, 36))
        for ms, label, color, style in REFERENCE_LINES_MS:
            ax.axvline(ms, color=color, linestyle=style, linewidth=1.0, label=label)
        ax.set_xlabel(xlabel)
        ax.grid(axis="y", visible=False)
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt=caption)


def cycle_lines_figure(points: Sequence[dict], sizes: Sequence[int], name: str, caption: str,
                       fmt: str = "png"):
    """Frame time against memory cycle, one line per n of ``sizes``, markers coloured by
    bottleneck; ``points`` are dicts with ``n``, ``cycle_ns``, ``frame_time_s`` and
    ``bottleneck``.  Returns the Figure ``name.fmt``."""
    from matplotlib.lines import Line2D
    styles = ("-", "--", "-.", ":")
    greys = ("#222222", "#555555", "#888888", "#aaaaaa")
    with figure(8.0, 4.6) as fig:
        ax = fig.subplots()
        for k, n in enumerate(sizes):
            pts = sorted((p for p in points if p["n"] == n), key=lambda p: p["cycle_ns"])
            xs = [p["cycle_ns"] for p in pts]
            ys = [p["frame_time_s"] * 1e3 for p in pts]
            ax.plot(xs, ys, linestyle=styles[k % 4], color=greys[k % 4], linewidth=1.2,
                    label=f"n = {n}", zorder=3)
            ax.scatter(xs, ys, s=12, zorder=4,
                       c=[UNIT_COLORS.get(p["bottleneck"], "#999999") for p in pts])
        reference_lines(ax, [p["frame_time_s"] * 1e3 for p in points])
        ax.set_xlabel("memory cycle (ns)")
        ax.set_ylabel("frame time (ms)")
        handles, labels = ax.get_legend_handles_labels()
        for u in UNIT_ORDER:
            if any(p["bottleneck"] == u for p in points):
                handles.append(Line2D([], [], marker="o", linestyle="none",
                                      color=UNIT_COLORS[u], markersize=5))
                labels.append(f"limited by {unit_label(u)}")
        ax.legend(handles, labels, loc="upper left", frameon=True, framealpha=0.9, ncol=2)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="frame time against memory cycle")


def tornado_figure(entries: Sequence[dict], view: str, name: str, caption: str,
                   fmt: str = "png"):
    """Horizontal bars of the frame-time change (us) when each assumption of ``entries``
    (:func:`~dse.report.reproduce.assumptions.compute_assumptions`'s tornado, largest
    first) is halved and doubled, on ``view`` ("standard" or "full_screen").  Returns
    the Figure ``name.fmt``."""
    n = len(entries)
    with figure(8.0, 0.32 * n + 1.3) as fig:
        ax = fig.subplots()
        for k, e in enumerate(entries):
            y = n - 1 - k
            for f, color in (("x0.5", "#56B4E9"), ("x2", "#D55E00")):
                dv = e["views"][view][f]["delta_s"] * 1e6
                ax.barh(y, dv, height=0.7, color=color, label=f if k == 0 else None)
        ax.axvline(0, color="#222222", linewidth=0.8)
        ax.set_yticks([n - 1 - k for k in range(n)])
        ax.set_yticklabels([e["key"] for e in entries])
        ax.set_xlabel("frame time change (us)")
        ax.legend(loc="lower right", frameon=False)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt=caption)
