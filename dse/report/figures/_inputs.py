"""Figures of a report's other inputs: the tier benchmark (run time against error) and a
calibration's posterior-predictive bands."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ._style import figure, finish, reference_lines

__all__ = ["bench_figure", "bands_figure"]


def bench_figure(rows: Sequence[dict], name: str, caption: str, fmt: str = "png"):
    """The tier benchmark's run time per point (s) against relative error, log-log, one
    colour per tier; a zero error (the exact tiers, the event reference) is drawn on
    a dotted floor a decade below the smallest non-zero error.  ``rows`` are
    :func:`dse.report.data.inputs.bench_records` records.  Returns the Figure
    ``name.fmt``, or None without records."""
    if not rows:
        return None
    tiers = sorted({r["tier"] for r in rows})
    errs = [abs(r["error"]) for r in rows if r["error"]]
    floor = min(errs) / 10 if errs else 1e-12
    palette = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")
    with figure(6.8, 3.8) as fig:
        ax = fig.subplots()
        for k, t in enumerate(tiers):
            pts = [r for r in rows if r["tier"] == t]
            ax.scatter([r["run_s"] for r in pts],
                       [abs(r["error"]) if r["error"] else floor for r in pts],
                       s=22, color=palette[k % len(palette)], label=t, alpha=0.85)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.axhline(floor, color="#999999", linewidth=0.8, linestyle=":")
        ax.text(ax.get_xlim()[0], floor, " exact (0) drawn here", va="bottom", fontsize=7,
                color="#666666")
        ax.set_xlabel("run time per point (s)")
        ax.set_ylabel("relative error against the event model")
        ax.legend(title="tier", frameon=False, loc="upper left", bbox_to_anchor=(1.0, 1.0))
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="benchmark: run time against error")


def bands_figure(points: Sequence[dict], quantity: str, unit: str, name: str, caption: str,
                 fmt: str = "png"):
    """A calibration's posterior-predictive points: the median of each point with its
    68 % and 95 % bands (bars) and, where the point has one, the published or measured
    value (a cross).  ``points`` are dicts with ``median``, ``q16``/``q84``,
    ``q025``/``q975``, ``label`` and optional ``published``; ``quantity`` and ``unit``
    label the y axis (seconds are drawn in ms, with the reference lines for a frame
    time).  Returns the Figure ``name.fmt``, or None when no point has a median."""
    pts = [p for p in points if "median" in p]
    if not pts:
        return None
    scale, shown = (1e3, "ms") if unit == "s" else (1.0, unit)
    with figure(max(6.0, 0.5 * len(pts) + 2.5), 3.8) as fig:
        ax = fig.subplots()
        xs = np.arange(len(pts))
        for lo, hi, w, c, lab in (("q025", "q975", 0.6, "#9ecae1", "95 % band"),
                                  ("q16", "q84", 0.3, "#4292c6", "68 % band")):
            if all(lo in p and hi in p for p in pts):
                ax.bar(xs, [(p[hi] - p[lo]) * scale for p in pts], w,
                       bottom=[p[lo] * scale for p in pts], color=c, label=lab)
        ax.scatter(xs, [p["median"] * scale for p in pts], color="#08306b", s=16, zorder=4,
                   label="median")
        pub = [(x, p["published"] * scale) for x, p in zip(xs, pts) if "published" in p]
        if pub:
            ax.scatter([x for x, _ in pub], [y for _, y in pub], marker="x", color="#b00020",
                       s=40, zorder=5, label="published / measured")
        ax.set_xticks(xs)
        ax.set_xticklabels([str(p.get("label", i)) for i, p in enumerate(pts)], rotation=30,
                           ha="right")
        ax.set_ylabel(f"{quantity.replace('_', ' ')} ({shown})" if shown else quantity)
        if quantity.startswith("frame_time"):
            reference_lines(ax, [p["median"] * scale for p in pts])
        ax.legend(frameon=False, loc="upper left", bbox_to_anchor=(1.0, 1.0))
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="posterior-predictive bands")
