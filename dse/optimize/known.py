"""Objective values a design shows before it is evaluated: machine keys and model counts.

A search's objectives are of two kinds.  Some are known from the design alone: a
machine config key (``memory.cycle_ns``), the counts the machine model derives
from the configuration without timing a frame (``cost.*``, ``memory_bytes``,
``latency_s``, the empty pipeline's latency), and what the design costs on its parts
(``cost.memory_chips``, ``cost.logic_devices``, ``cost.price_usd``: docs/cost.md).  The others (``frame_time_s``,
``psnr_db``, ...) need the point evaluated.  :func:`known_values` gives the first
kind for a resolved point; a search uses them only to choose what to evaluate
next, never as results (the evaluated point's own fields are).
"""

from __future__ import annotations

import json
from typing import Optional

__all__ = ["known_values", "violation_predictor", "MODEL_FIELDS"]

#: Result fields the machine model gives from the configuration alone (besides cost.*).
MODEL_FIELDS = ("memory_bytes", "latency_s")


def _design_cost(cfg) -> dict:
    """What ``cfg`` costs on the parts it names (:func:`dse.cost.design_cost`: chips,
    devices, price, year), or {} when a part cannot meet it (the point is infeasible,
    which only its evaluation records)."""
    from ..api import logic_resources
    from ..cost import PartMismatch, design_cost, machine_parts
    try:
        parts = machine_parts(cfg)
    except PartMismatch:
        return {}
    return design_cost(cfg, parts, logic_resources(cfg) if parts.logic is not None else None)


def _model_value(timing, name: str, part_cost) -> Optional[float]:
    """``name`` from the machine model ``timing`` (or, for the part costs of
    :data:`dse.cost.COST_KEYS`, from ``part_cost()``, the machine's
    :func:`_design_cost`), or None when it needs a tier."""
    if name.startswith("cost."):
        from ..cost import COST_KEYS
        key = name[len("cost."):]
        v = part_cost().get(key) if key in COST_KEYS else timing.cost_dict.get(key)
        return None if v is None else float(v)
    if name == "memory_bytes":
        return float(timing.memory_bytes)
    if name == "latency_s":
        return timing.latency_ps * 1e-12
    return None


def known_values(objectives, leaves: frozenset, point) -> list[Optional[float]]:
    """Per objective (each with ``name`` and ``sense``), its value for the resolved
    point ``point`` (a :class:`dse.sweep.spec.PlannedPoint`) to minimise (``max``
    negated), or None when only an evaluation tells it."""
    timing = cfg = cost = None

    def part_cost() -> dict:
        """The design's part cost, worked out once for all its cost objectives."""
        nonlocal cost
        if cost is None:
            cost = _design_cost(cfg)
        return cost

    out: list[Optional[float]] = []
    for o in objectives:
        v: Optional[float] = None
        if o.name in leaves:
            raw = point.values.get(o.name)
            if raw is None:
                node = json.loads(point.config_json)
                for part in o.name.split("."):
                    node = node[part]
                raw = node
            v = None if isinstance(raw, bool) or not isinstance(raw, (int, float)) \
                else float(raw)
        elif o.name.startswith("cost.") or o.name in MODEL_FIELDS:
            if timing is None:
                from ..config.machine import MachineConfig
                from ..machine.timing import machine_timing
                cfg = MachineConfig.model_validate_json(point.config_json)
                timing = machine_timing(cfg)
            v = _model_value(timing, o.name, part_cost)
        out.append(None if v is None else (-v if o.sense == "max" else v))
    return out


def violation_predictor(spec):
    """A function ``(parameters, objectives) -> violation or None`` for the search
    ``spec``: the result constraints' violation of a design with those parameter values
    if its minimised objectives were ``objectives`` (a prediction), or None when a
    constraint reads a name that is neither an objective nor a parameter.  None when the
    search has no result constraint, or one it cannot predict."""
    from .fields import column_of, violation
    names = {o.name for o in spec.objectives} | set(spec.config.parameters)
    exprs = [e for _, e in spec.result_constraints]
    if not exprs or any(not set(e.names) <= names for e in exprs):
        return None

    def predict(params: dict, objectives: list) -> Optional[float]:
        """The largest violation of the result constraints on those values."""
        row = dict(params)
        for o, v in zip(spec.objectives, objectives):
            row[o.name if o.name in spec.leaves else column_of(o.name)] = \
                -v if o.sense == "max" else v
        return max(violation(e, row, spec.leaves) for e in exprs)
    return predict
