"""The search part of a report (``dse report DIR`` on a ``dse optimize`` folder).

Reads nothing itself: the caller passes the parsed ``front.json`` and
``history.json``.  Per workload: the front (parameters and objectives), the
hypervolume after each evaluation, and the interactive front of every
evaluated point (feasible ones in colour).
"""

from __future__ import annotations

from ..document.blocks import Document
from ..figures import history_figure
from ..text import fmt_num
from .front import ordered_objectives, search_front_section

__all__ = ["search_section"]

MAX_FRONT_ROWS = 30


def search_section(doc: Document, search: dict, rows_by_hash: dict, fmt: str) -> None:
    """A search's fronts: its objectives and constraints; per workload, how many designs
    were evaluated, met the constraints and are on the front, and the front's table
    (at most :data:`MAX_FRONT_ROWS` rows); the hypervolume history; and the
    interactive view of every evaluated design.  ``search`` is
    :func:`dse.report.data.inputs.read_search`'s dict, ``rows_by_hash`` the stored rows
    by config hash, ``fmt`` the figure format."""
    front, history = search["front"], search["history"]
    objectives = ordered_objectives(front)
    doc.h2("Search: the fronts")
    cons = front.get("constraints") or []
    doc.p(f"Search **{front.get('search', '?')}** (`dse optimize`): objectives "
          + ", ".join(f"`{k}` ({'minimised' if s == 'min' else 'maximised'})"
                      for k, s in objectives.items())
          + (("; constraints " + ", ".join(f"`{c}`" for c in cons)) if cons else "")
          + ". Each workload has its own front: the evaluated designs that meet every "
            "constraint and that no other such design beats in every objective.")
    evaluated = {w["workload"]: w.get("evaluations") or [] for w in history["workloads"]}
    for w in front["workloads"]:
        doc.h3(f"Front — {w['workload']}")
        doc.p(f"{w['evaluations']:,} designs evaluated, {w['feasible']:,} meet the "
              f"constraints, {len(w['front']):,} on the front.")
        params = sorted({k for p in w["front"] for k in p["parameters"]})
        rows = []
        for p in w["front"][:MAX_FRONT_ROWS]:
            rows.append([str(p["point_index"])] + [fmt_num(p["parameters"].get(k))
                                                   for k in params]
                        + [fmt_num(float(p["objectives"][k]), 5) for k in objectives])
        if rows:
            doc.table(["point"] + [f"`{k}`" for k in params] + [f"`{k}`" for k in objectives],
                      rows, caption="" if len(w["front"]) <= MAX_FRONT_ROWS else
                      f"The first {MAX_FRONT_ROWS} of {len(w['front'])} (all in front.json).")
    doc.figure(history_figure(history, "search-hypervolume",
                              "Hypervolume of each workload's front after each evaluation "
                              "(objectives mapped onto [0, 1] between the best and worst "
                              "feasible values found; reference point 1.1).", fmt))
    doc.p("Below, every evaluated design of one workload at a time: the search's front is "
          "recomputed in the two objectives shown, among the designs that pass the filter.")
    search_front_section(doc, front, rows_by_hash, evaluated)
