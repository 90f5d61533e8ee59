"""The report of one sweep, as a Document (no I/O: the caller reads and writes).

    results (+ a traced point, benchmark, calibration) -> Document -> Markdown, HTML

Sections: the question; frame time against each axis and over pairs of axes;
what limits each point (bottleneck map, utilisation, pipeline timeline);
cost against speed with the Pareto front; sensitivity; image quality,
benchmark and calibration when present; failed points; every point.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from itertools import combinations
from typing import Optional

from ..figures import bands_figure, bench_figure, cost_figure, sensitivity_figure, \
    utilisation_figure
from ..data.cost import COST_MEASURES, point_cost, speed_cost_front
from ..document.blocks import Document
from ..figures import UNIT_ORDER, axis_label, unit_label
from ..reproduce.paper import PAPER_FRAME_S
from ..text import fmt_num
from ..figures import gantt_figure
from ..figures import bottleneck_figure, heatmap_figure
from ..data.cells import bottleneck_of, cell_grid
from .replay import Replay, describe
from ..figures import response_figure
from ..data.results import Axis, SweepResults
from ..data.sensitivity import sensitivities
from ..data.workloads import FOLLOWS_N, Workload, split_axes, split_workloads, strata

__all__ = ["ReportInputs", "sweep_document", "MAX_TABLE_ROWS", "MAX_PAIRS", "ms"]

MAX_TABLE_ROWS = 100
MAX_PAIRS = 6
FPS_30_S = 1 / 30
FPS_60_S = 1 / 60


@dataclass
class ReportInputs:
    """What a sweep report is made from besides the results themselves."""
    fmt: str = "png"
    replay: Optional[Replay] = None
    replay_problem: str = ""
    bench: list = field(default_factory=list)
    bench_files: list = field(default_factory=list)
    predictive: list = field(default_factory=list)     # parsed predictive.json documents
    search: Optional[dict] = None     # front.json and history.json of a dse optimize folder


def ms(seconds: Optional[float]) -> str:
    """Seconds as milliseconds, 5 significant digits."""
    if seconds is None:
        return "—"
    return f"{seconds * 1e3:.5g}"


def _values_text(a: Axis) -> str:
    if a.continuous:
        return (f"{len(a.values)} values from {a.labels[0]} to {a.labels[-1]} "
                "(continuous)")
    return ", ".join(a.labels)


def _question(doc: Document, res: SweepResults) -> None:
    meta = res.meta
    cfg0 = json.loads(res.rows[0]["config_json"])
    prov = res.provenance()
    counts = {"done": len(res.done), "failed": len(res.failed)}
    doc.h2("The question")
    doc.p(f"Sweep **{res.name}** (`{meta.get('sweep_file', '?')}`), read from "
          f"`{res.source}`. Every number and figure below comes from the stored results; "
          "only the pipeline timeline re-runs the event model, on one point.")
    items = [f"Machine: `{cfg0.get('name', 'machine')}`"
             + (f", {cfg0['description']}" if cfg0.get("description") else "") + ".",
             f"Scenes: {', '.join(res.scenes)}.",
             f"Tier asked: {meta.get('fidelity', '?')}; tier that ran: "
             f"{', '.join(res.tiers) or '—'}; outputs: {meta.get('outputs', 'timing')}.",
             f"Points: {len(res.rows):,} stored ({counts['done']:,} done, "
             f"{counts['failed']:,} failed) of {meta.get('planned_points', '?')} planned."]
    doc.bullets(items)
    if res.axes:
        rows = []
        for a in res.axes:
            follows = ", ".join(f"`{k}`" for k in a.derived)
            rows.append((f"`{a.key}`", axis_label(a.key), str(len(a.values)), _values_text(a),
                         follows or "—"))
        doc.table(("axis", "meaning", "levels", "values", "derived keys that follow it"),
                  rows, align=("l", "l", "r", "l", "l"))
    else:
        doc.p("No value varies between the points: the sweep is a single design point.")
    others = [k for k, v in res.derived.items() if not v]
    if res.constants or others:
        fixed = [f"`{k}` = {fmt_num(v)}" for k, v in res.constants.items()]
        fixed += [f"`{k}` (derived from several axes)" for k in others]
        doc.p("Fixed or derived by the sweep: " + "; ".join(fixed) + ".")
    git = prov["git_revision"] or "not recorded in the store"
    seeds = prov["seeds"]
    doc.h3("Provenance")
    doc.table(("item", "value"), [
        ("tool version", ", ".join(prov["tool_versions"])),
        ("git revision", git),
        ("sweep identity (SHA-256)", f"`{prov['identity'] or '—'}`"),
        ("config hashes", f"{prov['distinct_configs']:,} distinct; digest of the sorted list "
                          f"`{prov['config_hash_digest'][:16]}`"),
        ("seeds", "—" if seeds is None else
         f"per point, from its config hash: {seeds[0]} … {seeds[1]}"),
        ("wall time of the points", f"{prov['wall_total_s']:.3f} s in all; median "
                                    f"{(prov['wall_median_s'] or 0) * 1e3:.3g} ms, longest "
                                    f"{(prov['wall_max_s'] or 0) * 1e3:.3g} ms"),
    ], align=("l", "l"))


def _ranked_axes(res: SweepResults, sens) -> list[Axis]:
    order = {s.key: k for k, s in enumerate(sens)}
    return sorted(res.axes, key=lambda a: (order.get(a.key, len(order)), a.key))


def _frame_time(doc: Document, res: SweepResults, axes: list[Axis], inp: ReportInputs) -> None:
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
    _maps(doc, res, axes, "frame_time_s", "frame-time-maps", "Frame time (ms)", MAX_PAIRS,
          inp)


def _maps(doc: Document, res: SweepResults, axes: list[Axis], metric: str, name: str,
          what: str, limit: int, inp: ReportInputs) -> None:
    """Heat maps over pairs of axes; one figure per level combination of the categorical
    axes when there are few (their points are never pooled into one median)."""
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
    """Pairs of the most influential axes first: (0,1), (0,2), (1,2), (0,3), ..."""
    pairs = sorted(combinations(range(len(axes)), 2), key=lambda p: (p[1], p[0]))
    return [(axes[i], axes[j]) for i, j in pairs[:limit]]


def _level_table(doc: Document, res: SweepResults, axes: list[Axis]) -> None:
    """Frame time over the top axis (and the second, as columns, when small)."""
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


def _limits(doc: Document, res: SweepResults, axes: list[Axis], inp: ReportInputs,
            timeline: bool = True) -> None:
    done = res.done
    doc.h2("What limits each point")
    if not done:
        doc.p("No point finished.")
        return
    rows = []
    for u in UNIT_ORDER + ("none",):
        pts = [r for r in done if (r.get("bottleneck") or "none") == u]
        if pts:
            t = sorted(r["frame_time_s"] for r in pts)
            rows.append((unit_label(u), f"{len(pts):,}", f"{len(pts) / len(done):.1%}",
                         ms(t[0]), ms(t[-1])))
    doc.table(("limited by", "points", "share", "fastest (ms)", "slowest (ms)"), rows)
    if axes:
        a = axes[0]
        b = axes[1] if len(axes) > 1 else None
        doc.figure(bottleneck_figure(res, a, b, "bottleneck-map",
                                     "The unit that limits each cell's points, over the two "
                                     "most influential axes." if b is not None else
                                     "The unit that limits the points at each level of the "
                                     "most influential axis.", inp.fmt))
    urows = []
    for u in UNIT_ORDER:
        vals = sorted(float(r[f"utilization_{u}"]) for r in done
                      if r.get(f"utilization_{u}") is not None)
        if vals:
            urows.append((unit_label(u), f"{vals[len(vals) // 2]:.1%}", f"{vals[0]:.1%}",
                          f"{vals[-1]:.1%}"))
    if urows:
        doc.h3("Utilisation per unit")
        doc.p("A unit's utilisation is the fraction of the frame it spends serving rays; the "
              "bottleneck is the busiest unit.")
        doc.table(("unit", "median", "lowest", "highest"), urows)
        doc.figure(utilisation_figure(res, axes[0] if axes else None, "utilisation",
                                      "Utilisation of each unit over all points, and its "
                                      "median along the most influential axis.", inp.fmt))
    if timeline:
        _timeline(doc, res, inp)


def _timeline(doc: Document, res: SweepResults, inp: ReportInputs) -> None:
    doc.h3("Pipeline timeline")
    rp = inp.replay
    if rp is None:
        doc.p("No timeline: " + (inp.replay_problem or "no point was chosen") + ".")
        return
    row = rp.row
    doc.p(f"The event model re-run on {describe(row, res)}, traced ray by ray: frame "
          f"{ms(row['frame_time_s'])} ms, limited by {unit_label(row.get('bottleneck') or '?')}"
          ". Each unit's row shows when it serves each ray; hatched, a finished ray waits "
          "for room in the next FIFO (the unit downstream is slower); the steady state shows "
          "the bottleneck's rhythm." + (f" Note: {rp.note}." if rp.note else ""))
    if not rp.windows:
        return
    fig = gantt_figure(rp.windows, "timeline",
                       f"Pipeline Gantt chart of {describe(row, res)}: the first rays and the "
                       "steady state.", inp.fmt)
    doc.figure(fig)
    w = rp.windows[-1][0]
    rows = []
    for u in w.units:
        if w.count >= 2:
            period = (int(u.enter_ps[-1]) - int(u.enter_ps[0])) / (w.count - 1) / 1e3
        else:
            period = float("nan")
        rows.append((unit_label(u.name), f"{u.interval_ps / 1e3:g}", f"{u.latency_ps / 1e3:g}",
                     f"{period:.4g}"))
    doc.table(("unit", "busy per ray (ns)", "latency (ns)",
               "time between rays in the last window (ns)"), rows)


def _cost(doc: Document, res: SweepResults, inp: ReportInputs) -> None:
    done = res.done
    doc.h2("Cost against speed")
    if not done:
        doc.p("No point finished.")
        return
    costs = [point_cost(r) for r in done]
    keys = [k for k, _ in COST_MEASURES] + sorted({k for c in costs for k in c}
                                                  - {k for k, _ in COST_MEASURES})
    labels = dict(COST_MEASURES)
    doc.p("Hardware cost is counted in parts: the volume memory with all its copies "
          "(memory.copies x n³ x voxel bytes; the paper's 3 copies), VMU nodes, VCP tree "
          "nodes (n - 1 for a binary tree over n nodes) and c/α LUTs (one per VMU node). A "
          "point is on the Pareto front when no other point is both faster and cheaper in "
          "that measure.")
    rows = []
    # The simulator's further counts (banks, pipelines, ...) only where they vary.
    keys = [k for k in keys if any(k in c for c in costs) and
            (k in labels or len({c.get(k) for c in costs}) > 1)]
    for k in keys:
        vals = sorted(c[k] for c in costs if k in c)
        show = (lambda v: f"{v / 2 ** 20:,.6g}") if k == "memory_bytes" else fmt_num
        rows.append((labels.get(k, axis_label(k.removeprefix("cost_"))), show(vals[0]),
                     show(vals[-1]),
                     "yes" if vals[0] != vals[-1] else "no"))
    doc.table(("measure", "lowest", "highest", "varies"), rows)
    varying = [k for k in keys if len({c.get(k) for c in costs}) > 1]
    if not varying:
        doc.p("No cost measure varies over this sweep: every point is the same hardware, so "
              "the fastest point is the whole front.")
        return
    times = [r["frame_time_s"] * 1e3 for r in done]
    series = {k: [c.get(k, 0) for c in costs] for k in varying}
    doc.figure(cost_figure(times, series, labels, [r.get("bottleneck") for r in done],
                           "cost", "Cost measures against frame time; circled points joined "
                           "by the step line are the Pareto front. Vertical lines: 25 ms, 30 "
                           "and 60 frames/s.", inp.fmt))
    key = varying[0]
    front = speed_cost_front(times, [float(v) for v in series[key]])
    head = ["frame time (ms)"] + [labels.get(k, axis_label(k)) for k in varying] + ["point"]
    trows = []
    for i in front[:20]:
        c = costs[i]
        cells = [ms(done[i]["frame_time_s"])]
        for k in varying:
            cells.append(f"{c[k] / 2 ** 20:,.6g}" if k == "memory_bytes" else fmt_num(c[k]))
        trows.append(cells + [describe(done[i], res)])
    doc.table(head, trows, caption=f"The Pareto front in {labels.get(key, key)} against frame "
                                   f"time ({len(front)} points"
                                   + (", the first 20 shown" if len(front) > 20 else "") + ").")


def _sensitivity(doc: Document, res: SweepResults, sens, inp: ReportInputs) -> None:
    doc.h2("Sensitivity")
    if not sens:
        doc.p("Fewer than two finished points or no axis: nothing to rank.")
        return
    doc.p("Which swept parameters move frame time most. Variance share: the part of the "
          "spread of ln(frame time) that the axis explains alone (a first-order sensitivity "
          "index over the stored points). Elasticity: d ln T / d ln x, from pairs of points "
          "that differ only in that axis at neighbouring levels (median and range over the "
          "pairs: 0 where another unit limits, 1 where the frame time is proportional to x), "
          "or from a log-log least-squares fit when the design has no such pairs.")
    rows = []
    for k, s in enumerate(sens, start=1):
        if s.elasticity is None:
            e = rng = "—"
        else:
            e = f"{s.elasticity:+.3f}"
            rng = "—" if s.elasticity_low is None else \
                f"{s.elasticity_low:+.3f} … {s.elasticity_high:+.3f}"
        rows.append((str(k), axis_label(s.key), f"{s.variance_share:.1%}", e, rng,
                     s.method or "—"))
    doc.table(("rank", "axis", "variance share", "elasticity", "range over pairs", "from"),
              rows)
    doc.figure(sensitivity_figure(sens, "sensitivity", "Axes ranked by the share of the "
                                  "variance of ln(frame time) each explains alone.", inp.fmt))


#: Image metrics drawn as figures, in this order of preference (the others are tabled).
FIGURE_METRICS = ("psnr_db", "rms", "flip_mean", "max_error", "mean_error")
MAX_IMAGE_FIGURES = 3


def _images(doc: Document, res: SweepResults, axes: list[Axis], inp: ReportInputs) -> None:
    # Render wall times and speeds measure the run, not the image.
    metrics = [m for m in res.image_metrics() if not m.endswith(("wall_s", "_per_s"))]
    if not metrics:
        return
    doc.h2("Image quality")
    doc.p("Image metrics the renderer stored for these points (the machine's image, and its "
          "error against the reference renderer where the sweep asked for it).")
    rows = []
    for m in metrics:
        vals = sorted(float(r[m]) for r in res.done if isinstance(r.get(m), (int, float)))
        rows.append((f"`{m}`", fmt_num(vals[0]), fmt_num(vals[len(vals) // 2]),
                     fmt_num(vals[-1]), f"{len(vals):,}"))
    doc.table(("metric", "lowest", "median", "highest", "points"), rows)
    shown = [m for m in FIGURE_METRICS if m in metrics] or metrics
    for m in shown[:MAX_IMAGE_FIGURES]:
        safe = m.replace("_", "-")
        doc.figure(response_figure(res, m, axes, f"image-{safe}",
                                   f"{axis_label(m)} against each swept axis.", inp.fmt))
        _maps(doc, res, axes, m, f"image-{safe}-maps", axis_label(m), 2, inp)


def _bench(doc: Document, inp: ReportInputs) -> None:
    if not inp.bench:
        return
    doc.h2("Benchmark: run time against error")
    doc.p("From the tier benchmark (" + ", ".join(f"`{f}`" for f in inp.bench_files)
          + "): each tier's run time per point against its error relative to the event "
          "model.")
    rows = []
    for t in sorted({r["tier"] for r in inp.bench}):
        pts = [r for r in inp.bench if r["tier"] == t]
        run = sorted(r["run_s"] for r in pts)
        err = max(abs(r["error"]) for r in pts)
        rows.append((t, str(len(pts)), f"{run[len(run) // 2]:.3g}",
                     "0 (exact)" if err == 0 else f"{err:.2e}"))
    doc.table(("tier", "points", "median run time (s)", "largest relative error"), rows)
    doc.figure(bench_figure(inp.bench, "bench", "Run time against relative error, per tier "
                            "(log-log; points with zero error sit on the dotted floor).",
                            inp.fmt))


def _calibration(doc: Document, inp: ReportInputs) -> None:
    if not inp.predictive:
        return
    doc.h2("Calibration: posterior-predictive bands")
    for k, pdoc in enumerate(inp.predictive):
        src = pdoc.get("_source", "?")
        pred = pdoc.get("predict") or {}
        for title, pts, quantity, unit in (
                ("observations", pdoc.get("observations") or [], "frame_time_s", "s"),
                ("predictions", pred.get("points") or [], pred.get("quantity", "value"),
                 pred.get("unit", ""))):
            pts = [p for p in pts if isinstance(p, dict) and "median" in p]
            if not pts:
                continue
            q = pts[0].get("quantity", quantity)
            u = pts[0].get("unit", unit if title == "predictions" else
                           ("s" if str(q).endswith("_s") else ""))
            doc.p(f"`{src}`, {title}: median and 68 % / 95 % credible bands of the model's "
                  f"{q}" + (", with the published or measured value" if any(
                      "published" in p or "observed" in p for p in pts) else "") + ".")
            rows = []
            for p in pts:
                pub = p.get("published", p.get("observed"))
                rows.append((str(p.get("label", "")), f"{p['median']:.5g}",
                             f"{p.get('q16', float('nan')):.5g} … "
                             f"{p.get('q84', float('nan')):.5g}",
                             f"{p.get('q025', float('nan')):.5g} … "
                             f"{p.get('q975', float('nan')):.5g}",
                             "—" if pub is None else f"{pub:.5g}"))
            doc.table(("point", f"median ({u})" if u else "median", "68 %", "95 %",
                       "published / observed"), rows)
            # An observation's measured value is drawn where a published one would be.
            shown = [dict(p, published=p["observed"]) if "observed" in p and
                     "published" not in p else p for p in pts]
            doc.figure(bands_figure(shown, str(q), u,
                                    f"bands-{k}-{title}",
                                    f"Posterior-predictive {title} of `{src}`.", inp.fmt))


def _failed(doc: Document, res: SweepResults) -> None:
    failed = res.failed
    if not failed:
        return
    doc.h2("Failed points")
    doc.p(f"{len(failed):,} points failed; they are left out of every figure and count "
          "above (grey hatched cells in the maps). `dse sweep FILE --retry-failed` runs them "
          "again.")
    rows = [(str(r["point_index"]), describe(r, res), (r.get("error") or "")[:160])
            for r in failed[:20]]
    doc.table(("point", "values", "error"), rows, align=("r", "l", "l"),
              caption="" if len(failed) <= 20 else f"The first 20 of {len(failed):,}.")


def _all_points(doc: Document, res: SweepResults) -> None:
    doc.h2("Every point")
    keys = [a.key for a in res.axes if a.key != "scene"]
    head = ["point", "scene"] + [f"`{k}`" for k in keys] + ["frame time (ms)"]
    if res.has_interval:
        head.append("99 % interval (ms)")
    head += ["limited by", "status"]
    rows = []
    for r in res.rows[:MAX_TABLE_ROWS]:
        cells = [str(r["point_index"]), r["scene"]] + [fmt_num(r.get(k)) for k in keys]
        cells.append(ms(r["frame_time_s"]))
        if res.has_interval:
            lo, hi = r.get("ci_low_s"), r.get("ci_high_s")
            cells.append("—" if lo is None else f"{ms(lo)} … {ms(hi)}")
        cells += [unit_label(r.get("bottleneck") or "—"), r["status"]]
        rows.append(cells)
    caption = "" if len(res.rows) <= MAX_TABLE_ROWS else \
        f"The first {MAX_TABLE_ROWS} of {len(res.rows):,} points; `dse export DIR --csv " \
        "FILE` writes them all."
    doc.table(head, rows, caption=caption)


class _Scoped:
    """A Document seen by one workload's sections: their headings become level 3 and
    name the workload, their figure files carry its number (PNGs with a palette: the page
    holds every workload's figures)."""

    def __init__(self, doc: Document, label: str, number: int) -> None:
        self.doc, self.label, self.number = doc, label, number

    def h2(self, text: str):
        return self.doc.h3(f"{text} — {self.label}")

    def h3(self, text: str):
        return self.doc.h3(f"{text} — {self.label}")

    def figure(self, fig):
        if fig is None:
            return self.doc
        import dataclasses
        stem, dot, ext = fig.name.rpartition(".")
        data = fig.data
        if fig.mime == "image/png":
            from ..figures import palette_png
            data = palette_png(data)
        return self.doc.figure(dataclasses.replace(fig, name=f"{stem}-w{self.number}{dot}{ext}",
                                                   data=data))

    def __getattr__(self, name):
        return getattr(self.doc, name)


def _workloads_section(doc: Document, res: SweepResults, workloads: list[Workload],
                       follows: bool) -> None:
    doc.h2("Workloads")
    doc.p(f"This sweep's points answer {len(workloads)} different rendering questions "
          "(workloads). A smaller volume is both cheaper and faster to render, so points of "
          "different workloads are never compared: every summary, map, sensitivity and "
          "Pareto front below is given per workload.")
    if follows:
        doc.p(f"`{FOLLOWS_N}` changes the workload: the built-in standard view renders the "
              f"whole n³ volume, so its points are grouped by `{FOLLOWS_N}` (for a scene file "
              f"the volume is fixed and `{FOLLOWS_N}` is the machine's capacity, a design "
              "parameter).")
    rows = []
    for w in workloads:
        done = w.results.done
        t = sorted(r["frame_time_s"] for r in done)
        rows.append((w.label, f"{len(w.results.rows):,}", f"{len(done):,}",
                     ms(t[0]) if t else "—", ms(t[-1]) if t else "—"))
    doc.table(("workload", "points", "done", "fastest (ms)", "slowest (ms)"), rows,
              align=("l", "r", "r", "r", "r"))


def _design_sections(doc, res: SweepResults, inp: ReportInputs, timeline: bool) -> None:
    sens = sensitivities(res.axes, res.done)
    axes = _ranked_axes(res, sens)
    _frame_time(doc, res, axes, inp)
    _limits(doc, res, axes, inp, timeline=timeline)
    _cost(doc, res, inp)
    _sensitivity(doc, res, sens, inp)
    _images(doc, res, axes, inp)


def sweep_document(res: SweepResults, inp: Optional[ReportInputs] = None) -> Document:
    """The whole report of a sweep."""
    inp = inp or ReportInputs()
    doc = Document(f"{'Search' if inp.search is not None else 'Sweep'} report: {res.name}")
    _question(doc, res)
    if inp.search is not None:
        from .search import search_section
        search_section(doc, inp.search, {r["config_hash"]: r for r in res.rows}, inp.fmt)
    workloads, follows = split_workloads(res)
    if len(workloads) <= 1:
        _design_sections(doc, res, inp, True)
    else:
        _workloads_section(doc, res, workloads, follows)
        traced = inp.replay.row["point_index"] if inp.replay is not None else None
        for w in workloads:
            doc.h2(f"Workload: {w.label}")
            here = traced is not None and any(r["point_index"] == traced
                                              for r in w.results.rows)
            _design_sections(_Scoped(doc, w.label, w.index + 1), w.results, inp,
                             here or (traced is None and w.index == 0))
    from .front import front_section
    front_section(doc, workloads if len(workloads) > 1 else None, res)
    _bench(doc, inp)
    _calibration(doc, inp)
    _failed(doc, res)
    _all_points(doc, res)
    return doc
