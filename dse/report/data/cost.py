"""A design point's hardware cost, as the model counts it (``dse.machine.hardware``).

Reports have no cost formula of their own.  A stored sweep row carries the
model's counts already: ``memory_bytes`` and one ``cost_<part>`` column per
part that :func:`dse.machine.hardware.hardware_cost` counts
(:func:`dse.tiers.result.hardware_fields` puts them in every result).  A row
without them (a store written by hand, a test's) is counted by the same
model functions from its ``config_json``.

:data:`COST_MEASURES` are the measures every report shows; the model's
further counts (memory banks, pipelines, the FPGA fit, memory chips, price in US$, ...)
come along as ``cost_<part>`` keys, and ``power_w`` and ``energy_j`` of a row costed on
its parts (docs/cost.md), and are shown where they vary.  :func:`speed_cost_front` is
the optimizer's non-dominated filter (:func:`dse.optimize.hypervolume.non_dominated`)
over frame time and one cost measure, in the order a report lists a front.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from .results import is_number

__all__ = ["COST_MEASURES", "PART_MEASURES", "PART_COST_LABELS", "COST_LABELS", "point_cost",
           "speed_cost_front"]

#: Measures of what a design costs on its parts (dse.cost) beside ``cost_price_usd`` and
#: ``cost_memory_chips``: shown where a row has them.
PART_MEASURES = ("power_w", "energy_j")
#: Stored ``cost_`` columns that are not a measure to minimise.
_NOT_MEASURES = ("cost_price_year",)
#: Labels of what a design costs on its parts, as :func:`point_cost` names them.
PART_COST_LABELS = {"cost_price_usd": "price (US$)", "cost_memory_chips": "memory chips",
                    "cost_logic_devices": "FPGAs", "power_w": "power (W)",
                    "energy_j": "energy a frame (J)"}
#: (key, label with unit) of every measure, in the order reports show them.
COST_MEASURES = (("memory_bytes", "volume memory (MiB, all copies)"),
                 ("vmu_nodes", "VMU nodes"),
                 ("vcp_nodes", "VCP nodes"),
                 ("luts", "c/α LUTs"))
#: The label of every measure :func:`point_cost` names: the model's, then the parts'.
COST_LABELS = {**dict(COST_MEASURES), **PART_COST_LABELS}


def _model_cost(config_json: str) -> dict[str, int]:
    """``memory_bytes`` and the part counts of a stored config (JSON), from the model."""
    from ...config.machine import MachineConfig
    from ...machine.hardware import hardware_cost, memory_bytes
    cfg = MachineConfig.model_validate_json(config_json)
    return {"memory_bytes": memory_bytes(cfg), **hardware_cost(cfg)}


def point_cost(row: Mapping[str, Any]) -> dict:
    """The cost of a stored sweep row: ``{measure: count}`` for every key of
    :data:`COST_MEASURES`, then ``cost_<part>: count`` for each further numeric cost
    column the row has.

    A measure is read from the row's ``memory_bytes`` / ``cost_<measure>`` column when
    it has one, else counted by the model from ``row["config_json"]`` (a pydantic
    ValidationError when that is not a valid machine config)."""
    stored = {}
    for key, _ in COST_MEASURES:
        for col in (key, f"cost_{key}"):
            if is_number(row.get(col)):
                stored[key] = row[col]
    model = _model_cost(row["config_json"]) if len(stored) < len(COST_MEASURES) else {}
    out = {key: stored[key] if key in stored else model[key] for key, _ in COST_MEASURES}
    for col, v in row.items():
        if col.startswith("cost_") and col[5:] not in out and col not in _NOT_MEASURES \
                and is_number(v):
            out[col] = v
    for col in PART_MEASURES:            # what the design costs on its parts, where stored
        if is_number(row.get(col)):
            out[col] = row[col]
    return out


def speed_cost_front(times: Sequence[float], costs: Sequence[float]) -> list[int]:
    """Indices of the points no other is at least as fast and as cheap as, and better in
    one (both minimised; of equal points, the first), by increasing time, then cost.

    The filter is the optimizer's (:func:`dse.optimize.hypervolume.non_dominated`);
    only the order is the report's."""
    from ...optimize.hypervolume import non_dominated
    front = non_dominated(list(zip(times, costs)))
    return sorted(front, key=lambda i: (times[i], costs[i], i))
