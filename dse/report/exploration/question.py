"""The sweep report's opening: the question a sweep asks (its machine, scenes, axes
and provenance) and, when its points answer several, the workloads.

The axes table comes from :func:`dse.report.data.results.find_axes` (which
columns were swept, which follow an axis, which are constant).  The provenance
table gives the tool versions, the git revision when the store records one, the
sweep's identity, a digest of the points' config hashes (two stores of the same
points have the same digest), the seeds and the points' wall time."""

from __future__ import annotations

import json

from ..data.results import SweepResults
from ..data.workloads import FOLLOWS_N, Workload
from ..document import Document
from ..figures import axis_label
from ..text import fmt_num
from .shared import ms, values_text

__all__ = ["question_section", "workloads_section"]


def question_section(doc: Document, res: SweepResults) -> None:
    """The question: the sweep's name and file, machine, scenes, tiers and point
    counts; a table of the axes (levels, values, the derived keys that follow each);
    the constants; and the provenance table."""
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
            rows.append((f"`{a.key}`", axis_label(a.key), str(len(a.values)), values_text(a),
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


def workloads_section(doc: Document, res: SweepResults, workloads: list[Workload],
                      follows: bool) -> None:
    """The workloads (:func:`dse.report.data.workloads.split_workloads`) and why points
    of different ones are never compared; ``follows`` says that ``volume.n`` changes
    the standard view's workload."""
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
