"""``DIR/front.json`` and ``DIR/history.json`` of a search (pure data, then one write each).

front.json::

    {"search": NAME, "objectives": {NAME: "min" | "max"}, "objective_order": [NAME, ...],
     "constraints": [...],
     "workloads": [{"workload": LABEL, "scene": NAME, "evaluations": N, "feasible": M,
                    "front": [{"point_index", "config_hash", "parameters": {...},
                               "objectives": {...}}, ...]}]}

The front is the non-dominated set of the workload's feasible evaluations
(every result constraint holds), ordered by the first objective.

history.json::

    {"search": NAME, "reference": 1.1, "workloads": [{"workload": LABEL,
      "ideal": {...}, "nadir": {...}, "hypervolume": [h1, h2, ...],
      "evaluations": [{"point_index", "config_hash", "parameters", "objectives",
                       "feasible"}, ...]}]}

``hypervolume[k]`` is the normalised hypervolume (:mod:`dse.optimize.hypervolume`)
of the feasible points among the first k + 1 evaluations, each objective
mapped onto [0, 1] between the best and worst feasible value the search found
for that workload; ``evaluations[k]`` is that evaluation (``objectives`` null
for a point whose evaluation failed).  Both files depend only on the search
file and its seed, not on what the store held before (a point found there is
the same point) nor on the executor.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..io.atomic import atomic_write
from .hypervolume import REFERENCE, non_dominated, normalised_hypervolume

__all__ = ["front_data", "history_data", "write_outputs", "FRONT_NAME", "HISTORY_NAME"]

FRONT_NAME = "front.json"
HISTORY_NAME = "history.json"


def _minimised(e, objectives) -> list[float]:
    """Evaluation ``e``'s objective values to minimise, in ``objectives`` order
    (``max`` objectives negated)."""
    return [(-e.objectives[o.name] if o.sense == "max" else e.objectives[o.name])
            for o in objectives]


def _feasible(res) -> list:
    """The workload's evaluations that did not fail and meet every result constraint."""
    return [e for e in res.evaluations if e.objectives is not None and e.violation == 0]


def _known(res) -> list:
    """The feasible evaluations and the feasible exact screen results (``screen:``)."""
    return _feasible(res) + [e for e in res.screened
                             if e.objectives is not None and e.violation == 0]


def front_of(res, objectives) -> list:
    """The front of workload result ``res``: its feasible evaluations (and exact screen
    results) that no other dominates (of equal ones, the first), ordered by the
    objectives, then point index."""
    feas = _known(res)
    idx = non_dominated([_minimised(e, objectives) for e in feas])
    front = [feas[i] for i in idx]
    front.sort(key=lambda e: (_minimised(e, objectives), e.point_index))
    return front


def front_data(spec, summary) -> dict:
    """The content of front.json (see the module docstring) for ``spec``'s search
    and its run ``summary``."""
    out = []
    for res in summary.workloads:
        extra = {} if res.screen is None else {"screen": res.screen,
                                               "front_exact": res.front_exact}
        out.append({"workload": res.label, "scene": res.scene, "algorithm": res.algorithm,
                    **extra,
                    "evaluations": len(res.evaluations), "feasible": len(_feasible(res)),
                    "front": [{"point_index": e.point_index, "config_hash": e.config_hash,
                               "parameters": e.parameters, "objectives": e.objectives}
                              for e in front_of(res, spec.objectives)]})
    return {"search": spec.config.name, "objectives": {o.name: o.sense
                                                         for o in spec.objectives},
            "objective_order": [o.name for o in spec.objectives],
            "constraints": list(spec.config.constraints), "workloads": out}


def hypervolume_history(res, objectives) -> tuple[list, list, list]:
    """(ideal, nadir, hypervolume after each evaluation) of workload result
    ``res``, in the minimised objectives; ([], [], zeros) when nothing was feasible."""
    feas = _feasible(res)
    if not feas:
        return [], [], [0.0] * len(res.evaluations)
    vecs = [_minimised(e, objectives) for e in feas]
    ideal = [min(v[k] for v in vecs) for k in range(len(objectives))]
    nadir = [max(v[k] for v in vecs) for k in range(len(objectives))]
    hist, pts = [], []
    for e in res.evaluations:
        if e.objectives is not None and e.violation == 0:
            pts.append(_minimised(e, objectives))
            pts = [pts[i] for i in non_dominated(pts)]
        hist.append(normalised_hypervolume(pts, ideal, nadir) if pts else 0.0)
    return ideal, nadir, hist


def history_data(spec, summary) -> dict:
    """The content of history.json (see the module docstring); ideal and nadir in
    the objectives' own sense (``max`` objectives not negated)."""
    out = []
    for res in summary.workloads:
        ideal, nadir, hist = hypervolume_history(res, spec.objectives)
        names = [o.name for o in spec.objectives]
        sign = {o.name: (-1 if o.sense == "max" else 1) for o in spec.objectives}
        out.append({"workload": res.label, "scene": res.scene,
                    "ideal": {n: sign[n] * v for n, v in zip(names, ideal)},
                    "nadir": {n: sign[n] * v for n, v in zip(names, nadir)},
                    "hypervolume": hist,
                    "evaluations": [{"point_index": e.point_index,
                                     "config_hash": e.config_hash,
                                     "parameters": e.parameters, "objectives": e.objectives,
                                     "feasible": e.objectives is not None and e.violation == 0}
                                    for e in res.evaluations]})
    return {"search": spec.config.name, "reference": REFERENCE, "workloads": out}


def _write(path: Path, data: dict) -> None:
    """``data`` as indented JSON with sorted keys, written whole or not at all."""
    atomic_write(path, json.dumps(data, indent=1, sort_keys=True, allow_nan=False) + "\n")


def write_outputs(spec, summary, out: Path) -> list[Path]:
    """Write front.json and history.json of the run ``summary`` into ``out``;
    returns their paths."""
    paths = [out / FRONT_NAME, out / HISTORY_NAME]
    _write(paths[0], front_data(spec, summary))
    _write(paths[1], history_data(spec, summary))
    return paths
