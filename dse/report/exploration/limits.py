"""The sweep report's section on what limits each point: the bottleneck units, the
bottleneck map, utilisation per unit and the traced pipeline timeline of one point.

A point's bottleneck is its stored ``bottleneck`` column (the model's rule,
:func:`dse.tiers.result.pick_bottleneck`); a unit's utilisation is its
``utilization_<unit>`` column.  The timeline is the one part of a sweep report
that runs the model again (:mod:`dse.report.exploration.replay`); its table
gives each unit's busy time and latency per ray and the measured time between
rays in the last window, which in the steady state is the bottleneck's interval."""

from __future__ import annotations

from ...machine.timing import UNIT_ORDER
from ..data.results import Axis, SweepResults
from ..document import Document
from ..figures import bottleneck_figure, gantt_figure, unit_label, utilisation_figure
from .shared import ReportInputs, describe, ms

__all__ = ["limits_section"]


def limits_section(doc: Document, res: SweepResults, axes: list[Axis], inp: ReportInputs,
                   timeline: bool = True) -> None:
    """What limits each point: the points per bottleneck unit, the bottleneck map over
    the two most influential axes, utilisation per unit (table and figure) and, when
    ``timeline``, the pipeline timeline of the traced point."""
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
        _timeline_section(doc, res, inp)


def _timeline_section(doc: Document, res: SweepResults, inp: ReportInputs) -> None:
    """The pipeline timeline of ``inp.replay``: which point was traced, its Gantt chart
    and a table of each unit's busy time, latency and measured spacing of rays in the
    last window; or why there is none."""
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
