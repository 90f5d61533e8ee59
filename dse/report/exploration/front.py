"""The interactive front of a sweep or search report: the data the inline script draws.

One :class:`~dse.report.document.Interactive` block per report, holding every
workload: each point's parameters (as written) and measures (frame time in
ms, the cost measures, image metrics, a search's objectives).  A sweep with
many points embeds each workload's front and a deterministic, evenly spaced
selection of the other points, at most ``MAX_POINTS`` in all, so the page
stays small (``docs/reports.md``).
"""

from __future__ import annotations

from typing import Optional

from ..data.cost import COST_LABELS, COST_MEASURES, PART_COST_LABELS, point_cost, \
    speed_cost_front
from ..data.results import SweepResults
from ..document.blocks import Document, Interactive
from ..figures import axis_label
from ..text import fmt_num

__all__ = ["front_section", "search_front_section", "ordered_objectives", "MAX_POINTS"]

#: Points embedded in the page at most (all workloads together).
MAX_POINTS = 3000
_NOTE = ("The HTML page (index.html) has an interactive version of this front: hover a "
         "point for its parameters and measures, click it to find it in the table, and "
         "filter by a limit on any measure.")


def _canon(obj) -> str:
    """``obj`` as canonical JSON (sorted keys, no spaces): the page's bytes do not depend on dict
    order."""
    from ...sweep.identity import canonical_json
    return canonical_json(obj)


def _thin(rows: list, keep: set, budget: int) -> list:
    """``rows`` when at most ``budget``; else the rows whose indices are in ``keep`` and
    an evenly spaced selection of the others, ``budget`` in all, in the rows' order."""
    if len(rows) <= budget:
        return rows
    others = [i for i in range(len(rows)) if i not in keep]
    room = max(0, budget - len(keep))
    step = len(others) / room if room else 0
    chosen = set(keep) | {others[int(k * step)] for k in range(room)}
    return [rows[i] for i in sorted(chosen)]


def _sweep_measures(rows: list[dict], costs: list[dict]) -> tuple[list[dict], list[str]]:
    """``(measures, cost keys)`` of the view over the done ``rows`` and their ``costs``
    (:func:`~dse.report.data.cost.point_cost` of each): frame time (ms), every cost
    measure that varies and PSNR when stored."""
    labels = COST_LABELS
    # What the designs cost on their parts first (price, chips, power), where stored.
    keys = [k for k in PART_COST_LABELS if all(k in c for c in costs)
            and len({c[k] for c in costs}) > 1]
    keys += [k for k, _ in COST_MEASURES if len({c.get(k) for c in costs}) > 1]
    measures = [{"key": "frame_time_ms", "label": "frame time (ms)", "sense": "min"}]
    measures += [{"key": k, "label": labels[k].replace("(MiB, all copies)", "(bytes)")
                  if k == "memory_bytes" else labels[k], "sense": "min"} for k in keys]
    if any(isinstance(r.get("psnr_db"), (int, float)) for r in rows):
        measures.append({"key": "psnr_db", "label": "PSNR (dB)", "sense": "max"})
    return measures, keys


def _point(row: dict, cost: dict, params: list[str], axes_by_key: dict,
           cost_keys: list[str]) -> dict:
    """One point of the view: its index, its parameters as written (``params``), its
    measures (frame time in ms, the ``cost_keys`` of its ``cost``, PSNR)."""
    v = {"frame_time_ms": row["frame_time_s"] * 1e3}
    for k in cost_keys:
        if k in cost:
            v[k] = cost[k]
    if isinstance(row.get("psnr_db"), (int, float)):
        v["psnr_db"] = float(row["psnr_db"])
    p = {}
    for k in params:
        a = axes_by_key.get(k)
        val = row.get(k)
        p[k] = a.label_of(val) if a is not None and val in a.values else fmt_num(val)
    return {"i": row["point_index"], "p": p, "v": v}


def _view_block(name: str, data: dict, note: str = _NOTE) -> Interactive:
    """The :class:`~dse.report.document.Interactive` front view ``name`` drawing ``data``."""
    return Interactive(name, "front", _canon(data), note)


def front_section(doc: Document, workloads: Optional[list], res: SweepResults) -> None:
    """The sweep's interactive front (frame time against cost), one view of all
    ``workloads`` (or of every point of ``res`` when None), each workload's front and
    an even selection of its other points (at most :data:`MAX_POINTS` in all).  Nothing
    when no cost measure varies or no point is done."""
    groups = [(w.label, w.results.done) for w in workloads] if workloads else \
        [("all points", res.done)]
    costs = [[point_cost(r) for r in done] for _, done in groups]
    measures, cost_keys = _sweep_measures([r for _, done in groups for r in done],
                                          [c for cs in costs for c in cs])
    if not cost_keys or not any(done for _, done in groups):
        return
    params = [a.key for a in res.axes if a.key != "scene"]
    axes_by_key = {a.key: a for a in res.axes}
    per = max(50, MAX_POINTS // len(groups))
    out = []
    for (label, done), cs in zip(groups, costs):
        if not done:
            continue
        front = set(speed_cost_front([r["frame_time_s"] for r in done],
                                     [float(c.get(cost_keys[0], 0)) for c in cs]))
        kept = _thin(list(range(len(done))), front, per)
        out.append({"label": label, "points": [_point(done[i], cs[i], params, axes_by_key,
                                                      cost_keys) for i in kept]})
    data = {"workloads": out, "measures": measures, "params": params,
            "x": "frame_time_ms", "y": cost_keys[0], "filter": "frame_time_ms"}
    drawn = sum(len(w["points"]) for w in out)
    total = sum(len(done) for _, done in groups)
    doc.h2("Explore the front")
    doc.p("Each point is a design; the red points joined by the step line are the designs "
          "no other is both faster and cheaper than, in the measures chosen, among the points "
          "that pass the filter. One workload at a time: fronts are never drawn across "
          "workloads." + (f" {drawn:,} of {total:,} done points are drawn (every front "
                          "point, and an even selection of the others)."
                          if drawn < total else ""))
    doc.add(_view_block("front-view", data))


def ordered_objectives(front: dict) -> dict[str, str]:
    """The objectives of a parsed ``front.json`` (name -> "min" or "max"), those its
    ``objective_order`` names first, in that order, then the others in file order."""
    objectives = front.get("objectives") or {}
    order = [k for k in front.get("objective_order") or [] if k in objectives]
    order += [k for k in objectives if k not in order]
    return {k: objectives[k] for k in order}


def search_front_section(doc: Document, front: dict, rows_by_hash: dict,
                         evaluated: dict) -> None:
    """A search's interactive front: every evaluated point of each workload of
    ``front.json`` (``evaluated``: workload -> history evaluations), its objectives
    (and frame time from its stored row, ``rows_by_hash``), feasible or not by the
    search's constraints."""
    objectives = ordered_objectives(front)
    measures = [{"key": k, "label": axis_label(k) if "." in k else k, "sense": sense}
                for k, sense in objectives.items()]
    if "frame_time_s" not in objectives:
        measures.append({"key": "frame_time_s", "label": "frame_time_s", "sense": "min"})
    params: list[str] = []
    out = []
    for w in front.get("workloads", []):
        pts = []
        for e in evaluated.get(w["workload"], []):
            for k in e["parameters"]:
                if k not in params:
                    params.append(k)
            v = {k: float(x) for k, x in (e["objectives"] or {}).items()}
            row = rows_by_hash.get(e["config_hash"]) or {}
            if "frame_time_s" not in v and isinstance(row.get("frame_time_s"), (int, float)):
                v["frame_time_s"] = float(row["frame_time_s"])
            pts.append({"i": e["point_index"], "f": e["feasible"], "v": v,
                        "p": {k: fmt_num(x) for k, x in e["parameters"].items()}})
        out.append({"label": w["workload"], "points": pts[:MAX_POINTS]})
    keys = [m["key"] for m in measures]
    data = {"workloads": out, "measures": measures, "params": params, "x": keys[0],
            "y": keys[1] if len(keys) > 1 else keys[0], "filter": keys[0]}
    doc.add(_view_block("search-front-view", data))
