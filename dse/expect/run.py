"""Evaluating expectations (``dse check``) and two models side by side (``dse diff``).

A case is simulated through :func:`dse.api.simulate` on its model (with its ``set``
overrides), scene, tier and seed, and its pinned fields are read from the result's
JSON (``dse simulate --json``'s object), so a check pins exactly what a user sees.
"""

from __future__ import annotations

import json
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Sequence

from .compare import Row, compare_value, field_value
from .spec import Case, Expectations, load_expectations

__all__ = ["in_case", "CheckReport", "run_check", "evaluate_case", "diff_models", "DIFF_FIELDS",
           "write_updated"]

#: What ``dse diff`` compares unless told otherwise.
DIFF_FIELDS = ("frame_time_s", "frames_per_s", "latency_s", "initiation_interval_s",
               "bottleneck", "rays_dispatched")


@dataclass
class CheckReport:
    """What ``dse check`` found: the file, one row per pinned field, and whether the
    file was rewritten (``--update``)."""
    path: Path
    rows: list = field(default_factory=list)
    updated: bool = False

    @property
    def moved(self) -> list:
        """The rows outside their tolerance."""
        return [r for r in self.rows if not r.ok]

    @property
    def ok(self) -> bool:
        """True when no row moved."""
        return not self.moved

    def to_json(self) -> dict:
        """JSON-safe report (what ``dse check --json`` prints)."""
        return {"file": str(self.path), "ok": self.ok, "updated": self.updated,
                "checked": len(self.rows), "moved": len(self.moved),
                "rows": [r.to_json() for r in self.rows]}


@contextmanager
def in_case(case: Case, source: str):
    """An InputError inside a case names the expectations file and the case first."""
    from ..errors import InputError
    try:
        yield
    except InputError as exc:
        raise InputError(str(exc), source=f"{source}: cases.{case.name}") from None


def evaluate_case(case: Case, fidelity: Optional[str] = None) -> dict:
    """The result object (``dse simulate --json``'s) of ``case``: its model, overrides,
    scene and seed, on ``fidelity`` when given, else the case's tier."""
    from ..api import simulate
    from ..config import load_machine, load_scene
    cfg = load_machine(case.model, list(case.overrides))
    scene = load_scene(case.scene) if case.scene is not None else None
    r = simulate(cfg, scene, fidelity=fidelity or case.fidelity,
                 source=str(case.scene) if case.scene else "(standard view)",
                 base_dir=case.scene.resolve().parent if case.scene else None,
                 seed=case.seed)
    return r.to_json()


def run_check(path: str | Path | Expectations, fidelity: Optional[str] = None,
              update: bool = False) -> CheckReport:
    """Every case of an expectations file (a path, or an :class:`Expectations` already
    loaded) against the model: a :class:`CheckReport`.  ``fidelity`` runs every case on
    that tier; with ``update`` the file's expected values are rewritten with the
    current ones (atomically).  InputError for a bad file, naming the case."""
    spec = path if isinstance(path, Expectations) else load_expectations(path)
    report = CheckReport(spec.path)
    actuals = {}
    for case in spec.cases:
        with in_case(case, spec.source):
            result = evaluate_case(case, fidelity)
        got = {}
        for fname, expected in case.expect.items():
            actual = field_value(result, fname, spec.source, f"cases.{case.name}.expect.{fname}")
            got[fname] = actual
            report.rows.append(compare_value(case.name, fname, expected, actual,
                                             case.tolerances.get(fname)))
        actuals[case.name] = got
    if update:
        write_updated(spec, actuals)
        report.updated = True
    return report


def write_updated(spec: Expectations, actuals: dict) -> None:
    """Rewrite the file with ``actuals`` as the expected values; everything else kept.
    JSON stays JSON (by the file's suffix), anything else is written as YAML."""
    import copy

    from ..io.atomic import atomic_write
    data = copy.deepcopy(spec.data)
    for name, got in actuals.items():
        data["cases"][name]["expect"] = {**data["cases"][name]["expect"], **got}
    if spec.path.suffix.lower() == ".json":
        text = json.dumps(data, indent=1) + "\n"
    else:
        import yaml
        text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    atomic_write(spec.path, text)


def diff_models(model_a: str, model_b: str, scenes: Sequence[Optional[str]] = (None,),
                overrides: Sequence[tuple] = (), fidelity: str = "auto",
                fields: Sequence[str] = DIFF_FIELDS) -> list[Row]:
    """Rows of ``fields`` per scene of ``scenes`` (None: the standard view) for the model
    files ``model_a`` and ``model_b``, both with ``overrides``, on ``fidelity``: A as
    expected, B as actual (B - A is the change), compared exactly."""
    from pathlib import Path as P

    from ..io.shipped import shipped_path
    rows = []
    for scene in scenes:
        label = scene or "standard view"
        res = []
        for model in (model_a, model_b):
            case = Case(name=label, model=P(model), scene=shipped_path(scene) if scene else None,
                        overrides=tuple(overrides), fidelity=fidelity, seed=0, expect={},
                        tolerances={})
            res.append(evaluate_case(case))
        for fname in fields:
            a = field_value(res[0], fname, "--field", "")
            b = field_value(res[1], fname, "--field", "")
            rows.append(compare_value(label, fname, a, b, None))
    return rows
