"""Names an objective or constraint may use, and their values in a stored point.

A name is one of:

* a field of ``dse simulate --json``, dotted for nested ones
  (``frame_time_s``, ``cost.vcp_nodes``, ``units.lut.busy_s``,
  ``utilization.pvm``); ``ci_low_s`` / ``ci_high_s`` name the two ends of
  the sampled tier's ``ci_s``;
* ``psnr_db``: the machine's image against the reference renderer, on the
  workload's volume (asking for it makes every point render);
* a machine config key (``memory.cycle_ns``), whose value is the point's;
* in constraints only, the text fields ``bottleneck`` and ``frame_bottleneck``
  (``bottleneck != "vcp"``).

The store keeps results flat (``cost.vcp_nodes`` is the column
``cost_vcp_nodes``, see :mod:`dse.sweep.metrics`); :func:`column_of` maps a
name to its column.
"""

from __future__ import annotations

import ast
import json
from typing import Any, Optional

from ..sweep.expr import Expr, ExprError
from ..sweep.metrics import column_name
from ..sweep.store import FIXED_COLUMNS

__all__ = ["IMAGE_FIELDS", "TEXT_FIELDS", "result_fields", "column_of", "value_of", "violation",
           "objective_value"]

#: Image fields: a point renders when one of these is asked for.
IMAGE_FIELDS = ("psnr_db",)
_TOP = ("frame_time_s", "frames_per_s", "rays_total", "rays_dispatched", "rays_culled",
        "latency_s", "initiation_interval_s", "load_s", "ray_latency_mean_s",
        "ray_latency_max_s", "events", "error_bound_s", "ci_low_s", "ci_high_s", "frames",
        "run_s", "memory_bytes", "refresh_stall_s", "filter_busy_s", "rays_simulated",
        "memory_reads", "energy_j", "power_w")
#: What a design costs on its parts (dse.cost): ``cost.memory_chips`` ...
_PART_COSTS = ("memory_chips", "logic_devices", "price_usd", "price_year")
#: Text fields: usable in constraints (``bottleneck != "vcp"``), not as objectives.
TEXT_FIELDS = ("bottleneck", "frame_bottleneck")
_UNITS = ("rdp", "pvm", "lut", "vcp", "sp")
_UNIT_FIELDS = ("busy_s", "blocked_s", "rays", "interval_s", "latency_s", "instances")


def result_fields(cost_keys) -> list[str]:
    """Every numeric result name (``cost_keys``: the machine's cost measures)."""
    out = list(_TOP) + [f"cost.{k}" for k in (*cost_keys, *_PART_COSTS)]
    out += [f"utilization.{u}" for u in _UNITS]
    out += [f"units.{u}.{f}" for u in _UNITS for f in _UNIT_FIELDS]
    return out + list(IMAGE_FIELDS) + list(TEXT_FIELDS)


def column_of(name: str) -> str:
    """The store column of a result name."""
    col = column_name(name.replace(".", "_"))
    if col in FIXED_COLUMNS and col != "frame_time_s":
        col = "metric_" + col
    return col


def _config_value(row: dict, key: str) -> Any:
    """The value of machine key ``key`` in a stored row: its own column when the
    key was swept, else read from the row's config JSON (parsed once per row)."""
    if key in row:
        return row[key]
    cfg = row.get("_config")
    if cfg is None:
        cfg = row["_config"] = json.loads(row["config_json"])
    node: Any = cfg
    for part in key.split("."):
        node = node[part]
    return node


def value_of(row: dict, name: str, leaves: frozenset) -> Any:
    """The value of ``name`` for a stored point (KeyError when it has none)."""
    if name in leaves:
        return _config_value(row, name)
    v = row.get(column_of(name))
    if v is None:
        raise KeyError(name)
    return v


class _Env:
    """The names of an expression looked up in one stored row."""
    __slots__ = ("row", "leaves")

    def __init__(self, row: dict, leaves: frozenset) -> None:
        self.row, self.leaves = row, leaves

    def __getitem__(self, name: str) -> Any:
        """The value of ``name`` in the row (KeyError when it has none)."""
        return value_of(self.row, name, self.leaves)


def violation(expr: Expr, row: dict, leaves: frozenset) -> float:
    """0 when the constraint holds; else how far it is from holding (> 0).

    For a single comparison ``A <= B`` (or <, >=, >) the amount is the relative
    gap |A - B| / max(|B|, 1e-30), so the search is steered towards the boundary;
    any other expression gives 1 when false.
    """
    env = _Env(row, leaves)
    ok = expr.evaluate(env)
    if not isinstance(ok, bool):
        raise ExprError(f"must give true or false, gave {ok!r}")
    if ok:
        return 0.0
    body = expr._tree.body
    if isinstance(body, ast.Compare) and len(body.ops) == 1 and isinstance(
            body.ops[0], (ast.Lt, ast.LtE, ast.Gt, ast.GtE)):
        a = expr._eval(body.left, env)
        b = expr._eval(body.comparators[0], env)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)):
            return max(abs(a - b) / max(abs(b), 1e-30), 1e-12)
    return 1.0


def objective_value(row: dict, name: str, sense: str, leaves: frozenset) -> Optional[float]:
    """The objective as a number to minimise (``max`` objectives negated)."""
    v = value_of(row, name, leaves)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ExprError(f"{name} is {v!r}, not a number")
    return -float(v) if sense == "max" else float(v)
