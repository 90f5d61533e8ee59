"""The sweep report's frame-time section: the spread, the response against each axis,
a table over the top axis and heat maps over pairs of axes.

The points meeting the paper's 25 ms (:data:`~dse.report.reproduce.paper.PAPER_FRAME_S`),
30 and 60 frames/s are counted.  Categorical axes with at most
:data:`~dse.report.data.workloads.MAX_STRATA` level combinations are never
pooled: the section tables each combination, and the heat maps are drawn once
per combination over the two most influential numeric axes.  Otherwise up to
:data:`MAX_PAIRS` pairs of axes are mapped, most influential first."""

from __future__ import annotations

from itertools import combinations

from ..data.cells import bottleneck_of, cell_grid
from ..data.results import Axis, SweepResults
from ..data.workloads import split_axes, strata
from ..document import Document
from ..figures import axis_label, heatmap_figure, response_figure, unit_label
from ..reproduce.paper import PAPER_FRAME_S
from .shared import ReportInputs, describe, ms

__all__ = ["frame_time_section", "maps_section"]


MAX_PAIRS = 6


FPS_30_S = 1 / 30


FPS_60_S = 1 / 60


def frame_time_section(doc: Document, res: SweepResults, axes: list[Axis],
                       inp: ReportInputs) -> None:
    """Frame time: the fastest, median and slowest points and how many meet 25 ms, 30
    and 60 frames/s; a table per combination of the categorical levels; the sampled
    intervals and error bounds when there are any; the response figure over ``axes``
    (most influential first), the level table and the heat maps."""
    done = res.done
    doc.h2("Frame time")
    if not done:
        doc.p("No point finished: there is no frame time to show.")
        return
    by_t = sorted(done, key=lambda r: (r["frame_time_s"], r["point_index"]))
    fast, slow = by_t[0], by_t[-1]
    med = by_t[len(by_t) // 2]
    n = len(done)
    meets = [sum(1 for r in done if r["frame_time_s"] <= lim)
             for lim in (PAPER_FRAME_S, FPS_30_S, FPS_60_S)]
    doc.p(f"Over {n:,} done points the frame takes {ms(fast['frame_time_s'])} ms at the "
          f"fastest ({describe(fast, res)}), {ms(med['frame_time_s'])} ms at the median and "
          f"{ms(slow['frame_time_s'])} ms at the slowest ({describe(slow, res)}). "
          f"{meets[0]:,} points meet the paper's 25 ms, {meets[1]:,} reach 30 frames/s "
          f"(33.333 ms) and {meets[2]:,} reach 60 frames/s (16.667 ms).")
    groups = strata(res, done)
    if len(groups) > 1:
        rows = []
        for g in groups:
            t = sorted(r["frame_time_s"] for r in g.rows)
            rows.append((g.label, f"{len(t):,}", ms(t[0]), ms(t[len(t) // 2]), ms(t[-1]),
                         unit_label(bottleneck_of(g.rows)[0])))
        doc.table(("levels", "points", "fastest (ms)", "median (ms)", "slowest (ms)",
                   "limited by"), rows, align=("l", "r", "r", "r", "r", "l"),
                  caption="Frame time at each combination of the categorical axes' levels "
                          "(each a population of its own: no median is taken across them).")
    if res.has_interval:
        half = [((r["ci_high_s"] - r["ci_low_s"]) / 2 / r["frame_time_s"])
                for r in done if r.get("ci_low_s") is not None and r["frame_time_s"]]
        if half:
            doc.p(f"{len(half):,} points are sampled estimates with a 99 % confidence "
                  f"interval; the half-widths are {min(half):.3%} to {max(half):.3%} of the "
                  "frame time. The figures draw each interval on its point, and as a band "
                  "along a line that has one point per level.")
    bounds = [r.get("error_bound_s") for r in done if r.get("error_bound_s")]
    if bounds:
        doc.p(f"{len(bounds):,} points carry a non-zero error bound (largest "
              f"{ms(max(bounds))} ms): their tier is not exact there.")
    doc.figure(response_figure(res, "frame_time_s", axes, "frame-time",
                               "Frame time against each swept axis (most influential first). "
                               "Dots: points, coloured by the unit that limits them; lines: "
                               "median over the other axes; bands: their range. Horizontal "
                               "lines: the paper's 25 ms, 30 and 60 frames/s.", inp.fmt))
    _level_table(doc, res, axes)
    maps_section(doc, res, axes, "frame_time_s", "frame-time-maps", "Frame time (ms)",
                 MAX_PAIRS, inp)


def maps_section(doc: Document, res: SweepResults, axes: list[Axis], metric: str, name: str,
                 what: str, limit: int, inp: ReportInputs) -> None:
    """Heat maps of ``metric`` over pairs of ``axes`` (at most ``limit`` pairs, most
    influential first), one figure ``name``; with categorical axes of few level
    combinations, one map per combination over the two most influential numeric axes
    instead (their points never pooled).  ``what`` names the metric in the caption."""
    groups = strata(res, res.rows)
    if len(groups) > 1:
        split = {a.key for a in split_axes(res.axes)}
        numeric = [a for a in axes if a.key not in split]
        if len(numeric) < 2:
            return
        a, b = numeric[0], numeric[1]
        panels = [(a, b, SweepResults(res.source, res.meta, list(g.rows), res.value_columns,
                                      res.axes, res.constants, res.derived), g.label)
                  for g in groups]
        doc.figure(heatmap_figure(res, panels, metric, name,
                                  f"{what} over the two most influential numeric axes, one "
                                  "map per combination of the categorical axes' levels "
                                  f"({', '.join(sorted(split))}: never pooled); each cell is "
                                  "the median over its points, which differ in the other "
                                  "numeric axes only. Grey hatched cells have no finished "
                                  "point.", inp.fmt))
        return
    pairs = _pairs(axes, limit)
    if pairs:
        doc.figure(heatmap_figure(res, pairs, metric, name,
                                  f"{what} over pairs of axes; each cell is the median "
                                  "over its points. Grey hatched cells have no finished "
                                  "point.", inp.fmt))


def _pairs(axes: list[Axis], limit: int) -> list[tuple[Axis, Axis]]:
    """The first ``limit`` pairs of ``axes`` in the order (0, 1), (0, 2), (1, 2), (0, 3), ..."""
    pairs = sorted(combinations(range(len(axes)), 2), key=lambda p: (p[1], p[0]))
    return [(axes[i], axes[j]) for i, j in pairs[:limit]]


def _level_table(doc: Document, res: SweepResults, axes: list[Axis]) -> None:
    """Frame time at each level of the most influential discrete axis: the median, range
    and limiting unit, or, with a small second axis (a categorical one first), the
    median and limiting unit of each cell with its levels as the columns."""
    if not axes:
        return
    a = axes[0]
    small = [x for x in axes[1:] if not x.continuous and len(x.values) <= 8]
    # A categorical axis as the columns: its levels are shown apart, never pooled.
    b = next((x for x in small if x.kind == "categorical"), small[0] if small else None)
    if a.continuous:
        return
    g = cell_grid(res, a, b)
    header = [axis_label(a.key)]
    if b is not None:
        header += [f"{axis_label(b.key)} = {lab}" for lab in g.b_labels]
    else:
        header += ["median (ms)", "min (ms)", "max (ms)", "limited by"]
        if res.has_interval:
            header.append("99 % interval (ms)")
    rows = []
    for i, lab in enumerate(g.a_labels):
        if b is not None:
            cells = []
            for j in range(len(g.b_labels)):
                pts = g.cells.get((i, j), [])
                t = sorted(r["frame_time_s"] for r in pts)
                cells.append(f"{ms(t[len(t) // 2])} ({unit_label(bottleneck_of(pts)[0])})"
                             if t else ("failed" if (i, j) in g.failed else "—"))
            rows.append([lab] + cells)
        else:
            pts = g.cells.get((i, 0), [])
            t = sorted(r["frame_time_s"] for r in pts)
            if t:
                rows.append([lab, ms(t[len(t) // 2]), ms(t[0]), ms(t[-1]),
                             unit_label(bottleneck_of(pts)[0])])
                if res.has_interval:
                    lo = [r["ci_low_s"] for r in pts if r.get("ci_low_s") is not None]
                    hi = [r["ci_high_s"] for r in pts if r.get("ci_high_s") is not None]
                    rows[-1].append(f"{ms(min(lo))} … {ms(max(hi))}" if lo and hi else "—")
            else:
                rows.append([lab, "failed" if (i, 0) in g.failed else "—", "", "", ""]
                            + ([""] if res.has_interval else []))
    others = len(res.axes) > (2 if b is not None else 1)
    doc.table(header, rows, caption=(
        "Frame time in ms" + (" (median over the other axes)" if others else "")
        + (" and, in brackets, the unit that limits most of the points" if b is not None
           else "") + "."))
