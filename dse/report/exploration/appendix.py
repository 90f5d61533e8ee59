"""The sweep report's closing sections: the benchmark and calibration inputs when
given, the failed points and every point.

The benchmark's records are :func:`dse.report.data.inputs.bench_records`
(per tier and design point, run time and relative error against the event
model); :func:`bench_table` summarises them per tier for this report and for
the reproduction's.  A calibration's bands come from ``predictive.json``
(:func:`~dse.report.data.inputs.read_predictive`)."""

from __future__ import annotations

from ..data.results import SweepResults
from ..document import Document
from ..figures import bands_figure, bench_figure, unit_label
from ..text import fmt_num
from .shared import ReportInputs, describe, ms

__all__ = ["bench_table", "bench_section", "calibration_section", "failed_section",
           "points_section"]


MAX_TABLE_ROWS = 100


def bench_table(doc: Document, records: list[dict]) -> None:
    """Add a table of the benchmark ``records`` (:func:`dse.report.data.inputs.bench_records`):
    per tier, its points, median run time (s) and largest relative error."""
    rows = []
    for t in sorted({r["tier"] for r in records}):
        pts = [r for r in records if r["tier"] == t]
        run = sorted(r["run_s"] for r in pts)
        err = max(abs(r["error"]) for r in pts)
        rows.append((t, str(len(pts)), f"{run[len(run) // 2]:.3g}",
                     "0 (exact)" if err == 0 else f"{err:.2e}"))
    doc.table(("tier", "points", "median run time (s)", "largest relative error"), rows)


def bench_section(doc: Document, inp: ReportInputs) -> None:
    """The benchmark section, when ``inp.bench`` has records: the files they came from,
    :func:`bench_table` and the run time against error figure."""
    if not inp.bench:
        return
    doc.h2("Benchmark: run time against error")
    doc.p("From the tier benchmark (" + ", ".join(f"`{f}`" for f in inp.bench_files)
          + "): each tier's run time per point against its error relative to the event "
          "model.")
    bench_table(doc, inp.bench)
    doc.figure(bench_figure(inp.bench, "bench", "Run time against relative error, per tier "
                            "(log-log; points with zero error sit on the dotted floor).",
                            inp.fmt))


def calibration_section(doc: Document, inp: ReportInputs) -> None:
    """The calibration section, when ``inp.predictive`` holds parsed ``predictive.json``
    documents: for each, its observations and its predictions (those with a median),
    a table of median, 68 % and 95 % bands and the published or observed value, and
    the bands figure."""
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


def failed_section(doc: Document, res: SweepResults) -> None:
    """The failed points, when there are any: how many, and a table of the first 20 with
    their values and (the first 160 characters of) their error."""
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


def points_section(doc: Document, res: SweepResults) -> None:
    """Every point (the first :data:`MAX_TABLE_ROWS`): its index, scene, axis values,
    frame time in ms (with its sampled interval when the sweep has them), the unit
    that limits it and its status."""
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
