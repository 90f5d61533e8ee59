"""A design space evaluated once, as a lookup table, so search algorithms cost nothing to compare.

Every design of a finite search space (its parameters all lists of choices) is
resolved as the search resolves it (derived keys, parameter constraints, the machine
validated) and timed once in this process at the search's fidelity (``auto``: the
cheapest exact tier).  The table keeps, per design in the order of
``itertools.product`` over the parameters: its status (``ok``, ``failed``,
``dropped`` by a parameter constraint, ``invalid``), its objective values to minimise
(``max`` objectives negated), its result-constraint violation (0: feasible), the
values a search knows before evaluating it (:func:`dse.optimize.known.known_values`)
and the error bound of the tier that timed it.  A search run on the table
(:mod:`dse.bench.optimize_runs`) looks its evaluations up instead of timing them; its
budget still counts the distinct designs it asks for.

Tables are cached as JSON, keyed by the search text and the tool's version, in
``~/.cache/dse/optimize-bench`` (or the folder given).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

__all__ = ["Table", "build_table", "load_or_build", "search_data", "CACHE_DIR"]

CACHE_DIR = Path.home() / ".cache" / "dse" / "optimize-bench"


@dataclass
class Table:
    """A finite design space evaluated exhaustively (see the module docstring)."""
    name: str
    keys: list                 # parameter keys, in file order
    levels: list               # the choices of each key
    objectives: list           # [(name, sense)]
    status: list               # per design: ok | failed | dropped | invalid
    values: list               # per design: minimised objective vector, or None
    violation: list            # per design: result-constraint violation (0 = feasible)
    known: list                # per design: known minimised values (None where unknown)
    error_bound_s: list        # per design: the tier's error bound (None: not bounded)
    search: dict               # the search file's data (absolute paths)

    def spec(self):
        """The search of the table, loaded."""
        from ..optimize import search_from_data
        return search_from_data(self.search, self.name)

    @property
    def size(self) -> int:
        """The number of designs of the grid."""
        return len(self.status)

    def index(self, design: tuple) -> int:
        """The position of the design (a tuple of level indices) in the table."""
        k = 0
        for i, lv in zip(design, self.levels):
            k = k * len(lv) + i
        return k

    def design(self, k: int) -> tuple:
        """The level indices of design number ``k``."""
        out = []
        for lv in reversed(self.levels):
            out.append(k % len(lv))
            k //= len(lv)
        return tuple(reversed(out))

    def feasible(self, k: int) -> bool:
        """True when design ``k`` was evaluated and meets every result constraint."""
        return self.status[k] == "ok" and self.violation[k] == 0

    def to_json(self) -> dict:
        """The table as a JSON object."""
        return dict(self.__dict__)


def _judge(spec, row) -> tuple[Optional[list], float, Optional[float]]:
    """(minimised objectives or None, violation, error bound s) of one stored-style row."""
    from ..optimize.fields import objective_value, value_of, violation
    if row["status"] != "done":
        return None, 1.0, None
    vals = [objective_value(row, o.name, o.sense, spec.leaves) for o in spec.objectives]
    cons = [violation(e, row, spec.leaves) for _, e in spec.result_constraints]
    try:
        bound = value_of(row, "error_bound_s", spec.leaves)
    except KeyError:
        bound = None
    return vals, max(cons) if cons else 0.0, bound


def build_table(data: dict, name: str, workload: int = 0, say=None) -> Table:
    """Resolve and time every design of the search ``data`` (parsed search file, its
    parameters all lists of choices, paths absolute) on its workload number
    ``workload``: a :class:`Table`."""
    from ..optimize import search_from_data
    spec = search_from_data(data, name)
    from ..errors import InputError
    from ..optimize.known import known_values
    from ..sweep.point import ChunkContext, evaluate_chunk
    from ..sweep.run import plan_row, store_row
    from ..sweep.spec import resolve_point
    w = spec.workloads[workload]
    keys = list(spec.config.parameters)
    levels = spec.config.levels()
    if levels is None:
        raise InputError("must all be lists of choices (or short whole-number ranges) to "
                         "be enumerated", source=name, key="parameters")
    size = 1
    for lv in levels:
        size *= len(lv)
    status, values = ["dropped"] * size, [None] * size
    violation, known, bound = [1.0] * size, [None] * size, [None] * size
    planned = []
    for k, combo in enumerate(itertools.product(*levels)):
        try:
            p = resolve_point(spec.sweep, k, dict(zip(keys, combo)), w)
        except InputError:
            status[k] = "invalid"
            continue
        if p is not None:
            planned.append(p)
            known[k] = known_values(spec.objectives, spec.leaves, p)
    ctx = ChunkContext(spec.sweep.fidelity, spec.sweep.outputs, spec.sweep.scenes)
    for start in range(0, len(planned), 64):
        chunk = planned[start:start + 64]
        for p, outcome in zip(chunk, evaluate_chunk(ctx, [plan_row(p)[:5] for p in chunk])):
            vals, viol, eb = _judge(spec, store_row(spec.sweep, plan_row(p), outcome))
            status[p.index] = "ok" if vals is not None else "failed"
            values[p.index], violation[p.index], bound[p.index] = vals, viol, eb
        if say:
            say(f"  {name}: {min(start + 64, len(planned))}/{len(planned)} designs timed")
    return Table(name, keys, levels, [(o.name, o.sense) for o in spec.objectives], status,
                 values, violation, known, bound, data)


def load_or_build(data: dict, name: str, cache: Optional[Path], say=None,
                  workload: int = 0) -> Table:
    """The table of workload number ``workload`` of the search ``data`` from the cache
    folder ``cache``, built and cached when missing (``cache`` None: built, not cached)."""
    from .. import __version__
    text = json.dumps({"search": data, "workload": workload}, sort_keys=True)
    key = hashlib.sha256((text + __version__).encode()).hexdigest()[:16]
    path = None if cache is None else Path(cache) / f"{name}-{key}.json"
    if path is not None and path.is_file():
        return Table(**json.loads(path.read_text()))
    table = build_table(data, name, workload=workload, say=say)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(table.to_json()))
        tmp.replace(path)
    return table


if __name__ == "__main__":          # pragma: no cover - a manual helper
    t = load_or_build(json.loads(Path(sys.argv[1]).read_text()), Path(sys.argv[1]).stem,
                      CACHE_DIR, say=print)
    print(t.size, sum(s == "ok" for s in t.status))


def search_data(name: str, space: dict, budget: int = 1, algorithm: str = "auto",
                seed: int = 0, **extra) -> dict:
    """The search file data of a benchmark space (:mod:`dse.bench.optimize_spaces`)."""
    from .optimize_spaces import MODELS
    data = {"schema_version": 1, "name": name,
            "model": space.get("model") or str(MODELS / "akashi92.yaml"),
            "scenes": list(space["scenes"]),
            "parameters": {k: {"choices": list(v)} for k, v in space["parameters"].items()},
            "derived": dict(space["derived"]), "constraints": list(space["constraints"]),
            "objectives": dict(space["objectives"]), "budget": budget,
            "algorithm": algorithm, "seed": seed, "fidelity": space.get("fidelity", "auto")}
    data.update(extra)
    return data
