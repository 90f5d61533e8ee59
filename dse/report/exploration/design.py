"""The sweep report's sections on the designs: cost against speed with the Pareto
front, the sensitivity ranking of the axes, and image quality when the sweep
rendered images.

Cost is the model's (:func:`dse.report.data.cost.point_cost`: the stored
``memory_bytes`` and ``cost_*`` columns); the front in one measure against
frame time is the optimizer's non-dominated set
(:func:`~dse.report.data.cost.speed_cost_front`).  Memory is shown in MiB.
Image metrics are the renderer's columns (:meth:`SweepResults.image_metrics
<dse.report.data.results.SweepResults.image_metrics>`); run times and speeds
among them are left out, since they measure the run, not the image."""

from __future__ import annotations

from ..data.cost import COST_LABELS, COST_MEASURES, point_cost, speed_cost_front
from ..data.results import Axis, SweepResults
from ..document import Document
from ..figures import axis_label, cost_figure, response_figure, sensitivity_figure
from ..text import fmt_num
from .frame_time import maps_section
from .shared import ReportInputs, describe, ms

__all__ = ["cost_section", "sensitivity_section", "images_section"]


def _cost_text(key: str, value) -> str:
    """A cost measure's value for a table: memory in MiB, a count as it is."""
    return f"{value / 2 ** 20:,.6g}" if key == "memory_bytes" else fmt_num(value)


def cost_section(doc: Document, res: SweepResults, inp: ReportInputs) -> None:
    """Cost against speed: a table of each cost measure's range (the model's further
    counts where they vary), the cost figure and the Pareto front in the first varying
    measure (at most 20 rows); a sentence when no measure varies."""
    done = res.done
    doc.h2("Cost against speed")
    if not done:
        doc.p("No point finished.")
        return
    costs = [point_cost(r) for r in done]
    keys = [k for k, _ in COST_MEASURES] + sorted({k for c in costs for k in c}
                                                  - {k for k, _ in COST_MEASURES})
    labels = COST_LABELS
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
        rows.append((labels.get(k, axis_label(k.removeprefix("cost_"))),
                     _cost_text(k, vals[0]), _cost_text(k, vals[-1]),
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
        trows.append([ms(done[i]["frame_time_s"])] + [_cost_text(k, c[k]) for k in varying]
                     + [describe(done[i], res)])
    doc.table(head, trows, caption=f"The Pareto front in {labels.get(key, key)} against frame "
                                   f"time ({len(front)} points"
                                   + (", the first 20 shown" if len(front) > 20 else "") + ").")


def sensitivity_section(doc: Document, res: SweepResults, sens, inp: ReportInputs) -> None:
    """The sensitivity ranking ``sens`` (:func:`dse.report.data.sensitivity.sensitivities`)
    as a table (variance share, elasticity and its range, the method) and a figure."""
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


def images_section(doc: Document, res: SweepResults, axes: list[Axis], inp: ReportInputs) -> None:
    """Image quality, when the renderer stored image metrics (run times and speeds left
    out): their ranges, and up to :data:`MAX_IMAGE_FIGURES` of them (in the order of
    :data:`FIGURE_METRICS`) against each axis and over pairs of axes."""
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
        maps_section(doc, res, axes, m, f"image-{safe}-maps", axis_label(m), 2, inp)
