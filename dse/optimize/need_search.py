"""``dse need --vary``: the cheapest designs that meet a target frame rate, by a search.

The several-knobs answer to the inverse question; :mod:`dse.optimize.need_bisect`
solves one knob at a time, exactly, by bisection.  ``dse need --fps F --vary
KEY=LOW:HIGH --vary KEY=A,B,C ... --cost FIELD`` builds a search in memory (the
model and scene of the command, the varied keys as its design space,
``frame_time_s <= 1/F`` as its constraint, the cost and frame time as its
objectives), runs it with :func:`dse.optimize.run_search`, and names the
evaluated designs that meet the target, cheapest first (ties: the faster first).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..config.yamlsafe import parse_yaml
from ..errors import InputError

__all__ = ["NeedSearch", "need_by_search", "parse_vary", "DEFAULT_COST", "DEFAULT_BUDGET",
           "SHOWN"]

DEFAULT_COST = "cost.vmu_nodes"
DEFAULT_BUDGET = 60
#: Designs named in the answer.
SHOWN = 5


def parse_vary(item: str) -> tuple[str, dict]:
    """``KEY=LOW:HIGH`` (a range) or ``KEY=A,B,C`` (choices) as (key, the search file's
    parameter mapping): ``{low, high, integer}`` (integer for an integer key) or
    ``{choices: [...]}``, values parsed as YAML scalars.  InputError from ``--vary``
    when the item is malformed; the key itself is checked by the search."""
    from ..config.keys import leaf_kind, machine_leaf
    if "=" not in item:
        raise InputError("must be KEY=LOW:HIGH or KEY=A,B,C, e.g. memory.cycle_ns=20:200",
                         source="--vary", value=item)
    key, _, text = item.partition("=")
    key = key.strip()
    kind = leaf_kind(machine_leaf(key)) if machine_leaf(key) is not None else None
    if ":" in text and "," not in text:
        lo, _, hi = text.partition(":")
        try:
            low, high = float(parse_yaml(lo, "--vary")), float(parse_yaml(hi, "--vary"))
        except (TypeError, ValueError, InputError):
            raise InputError("LOW and HIGH must be numbers", source="--vary", key=key,
                             value=text) from None
        return key, {"low": low, "high": high, "integer": kind == "int"}
    values = []
    for part in text.split(","):
        if not part.strip():
            raise InputError("has an empty value", source="--vary", key=key, value=text)
        values.append(parse_yaml(part, "--vary"))
    return key, {"choices": values}


@dataclass
class NeedSearch:
    """The answer of ``dse need --vary``: the target, the cost measure, how many
    designs were evaluated and those that meet the target, cheapest first."""
    fps: float
    target_frame_s: float
    cost: str
    evaluated: int
    meeting: list            # of dse.optimize.engine.Evaluation, cheapest first
    out: Optional[str]

    def to_json(self) -> dict:
        """JSON-safe summary: the target, the counts and the SHOWN cheapest designs."""
        return {"fps": self.fps, "target_frame_time_s": self.target_frame_s,
                "cost": self.cost, "evaluated": self.evaluated,
                "meeting": len(self.meeting), "out": self.out,
                "cheapest": [{"point_index": e.point_index, "parameters": e.parameters,
                              "frame_time_s": e.objectives["frame_time_s"],
                              self.cost: e.objectives[self.cost]}
                             for e in self.meeting[:SHOWN]]}


def need_by_search(model: Optional[str], overrides: list, scene: Optional[str], *, fps: float,
                   vary: list[str], cost: str = DEFAULT_COST, budget: int = DEFAULT_BUDGET,
                   seed: int = 0, out: Optional[Path] = None, jobs: Optional[int] = None,
                   fidelity: str = "auto", progress: bool = False) -> NeedSearch:
    """The cheapest designs that render at ``fps`` on ``model`` (a path, None: the
    built-in defaults) with ``overrides`` fixed, on ``scene`` (a path, None: the
    standard view), moving the ``vary`` keys (``KEY=LOW:HIGH`` or ``KEY=A,B,C``,
    at least two) and minimising ``cost`` (a result field or machine key).

    Runs a search of ``budget`` evaluations (``seed``, ``fidelity``, ``jobs``) whose
    store is kept in ``out`` when given (resumable), else in a temporary folder
    removed afterwards.  Raises InputError for a bad target, knob or cost."""
    from .engine import run_search
    from .need_bisect import check_fps
    from .spec import search_from_data
    check_fps(fps)
    if len(vary) < 2:
        raise InputError("needs at least two knobs to search; for one knob use --knob KEY "
                         "(solved exactly by bisection)", source="--vary",
                         value=list(vary))
    params = dict(parse_vary(v) for v in vary)
    if len(params) != len(vary):
        raise InputError("names a key twice", source="--vary", value=list(vary))
    for key, _ in overrides:
        if key in params:
            raise InputError("is both --set and --vary: a key is either fixed or varied",
                             source="--set", key=key)
    target = 1.0 / fps
    data = {"schema_version": 1, "name": "need",
            "model": str(Path(model).resolve()) if model else None,
            "scenes": [str(Path(scene).resolve()) if scene else "standard"],
            "parameters": params, "derived": {k: v for k, v in overrides},
            "constraints": [f"frame_time_s <= {target!r}"],
            "objectives": {cost: "min", "frame_time_s": "min"}, "budget": budget,
            "seed": seed, "fidelity": fidelity}
    if cost == "frame_time_s":
        raise InputError("must be a cost measure, not the frame time", source="--cost",
                         value=cost)
    spec = search_from_data(data, "dse need --vary")
    tmp = None
    folder = Path(out) if out is not None else Path(
        tmp := tempfile.mkdtemp(prefix="dse-need-"))
    try:
        summary = run_search(None, folder, jobs=jobs, progress=progress, spec=spec)
    finally:
        if tmp is not None:
            import shutil
            shutil.rmtree(tmp, ignore_errors=True)
    w = summary.workloads[0]
    meeting = [e for e in w.evaluations if e.objectives is not None and e.violation == 0]
    meeting.sort(key=lambda e: (e.objectives[cost], e.objectives["frame_time_s"],
                                e.point_index))
    return NeedSearch(fps, target, cost, len(w.evaluations), meeting,
                      str(out) if out is not None else None)
