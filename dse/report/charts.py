"""The remaining report figures: utilisation, cost against speed, sensitivity, and the
benchmark's and calibration's results when a report has them."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from .figures import (UNIT_COLORS, UNIT_ORDER, axis_label, figure, finish, numeric_xaxis,
                      reference_lines, set_scale, unit_label)
from .pareto import pareto_front
from .results import Axis, SweepResults
from .sensitivity import Sensitivity

__all__ = ["utilisation_figure", "cost_figure", "sensitivity_figure", "bench_figure",
           "bands_figure"]


def utilisation_figure(results: SweepResults, axis: Optional[Axis], name: str, caption: str,
                       fmt: str = "png"):
    """Per-unit utilisation: its spread over all points, and its median along ``axis``."""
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


def cost_figure(times_ms: Sequence[float], costs: dict[str, Sequence[float]],
                labels: dict[str, str], units: Sequence[str], name: str, caption: str,
                fmt: str = "png"):
    """One panel per cost measure: cost against frame time, Pareto front marked."""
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
            front = pareto_front(times_ms, c)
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
        fig.legend(handles, names, loc="lower center", ncol=min(5, len(handles)),
                   frameon=False)
        fig.tight_layout(rect=(0, 0.08 if nrows == 1 else 0.05, 1, 1))
        return finish(fig, name, caption, fmt, alt="cost against frame time")


def sensitivity_figure(sens: Sequence[Sensitivity], name: str, caption: str,
                       fmt: str = "png"):
    """Ranked horizontal bars of the variance share, elasticity written beside each."""
    if not sens:
        return None
    with figure(7.5, 0.42 * len(sens) + 1.2) as fig:
        ax = fig.subplots()
        ys = list(range(len(sens)))[::-1]
        shares = [s.variance_share * 100 for s in sens]
        ax.barh(ys, shares, color="#4c72b0", height=0.6)
        for y, s, v in zip(ys, sens, shares):
            e = "" if s.elasticity is None else f"  elasticity {s.elasticity:+.2f}"
            ax.text(v + 1, y, f"{v:.1f} %{e}", va="center", fontsize=8)
        ax.set_yticks(ys)
        ax.set_yticklabels([axis_label(s.key) for s in sens])
        ax.set_xlim(0, 125)
        ax.set_xticks([0, 25, 50, 75, 100])
        ax.set_xlabel("share of the variance of ln(frame time) explained alone (%)")
        ax.grid(axis="y", visible=False)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="sensitivity ranking")


def bench_figure(rows: Sequence[dict], name: str, caption: str, fmt: str = "png"):
    """Run time against error, one colour per tier (log-log; zero error drawn at the floor)."""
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
    """Posterior-predictive medians with 68 % and 95 % bands (published values marked)."""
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
