"""A tier's result as flat columns: one scalar per name, units in the names.

``TimingResult.to_json()`` is nested (per-unit statistics, FIFO occupancy);
a table wants one value per column.  Nested mappings are joined with ``_``
(``units.vcp.busy_s`` -> ``units_vcp_busy_s``, ``utilization.vcp`` ->
``utilization_vcp``), so a leaf's unit suffix stays last.  A ``[low, high]``
pair named ``X_s`` becomes ``X_low_s`` and ``X_high_s``; any other list is
stored as JSON text.  Characters other than letters, digits and ``_`` become
``_`` (``rdp->pvm`` -> ``rdp_pvm``).
"""

from __future__ import annotations

import json
import re
from typing import Any

__all__ = ["flatten_metrics", "column_name", "DROPPED", "RENAMED"]

#: Keys of a result that are not metrics of the point: its tier wall time (the store
#: keeps the point's own) and what the fixed columns already say.
DROPPED = ("wall_s", "scene", "volume_dims")
#: ``fidelity`` of a result is the tier that actually ran (``auto`` picks one).
RENAMED = {"fidelity": "tier"}

_BAD = re.compile(r"[^0-9A-Za-z_]+")


def column_name(name: str) -> str:
    """A safe column name: letters, digits and underscores only."""
    return _BAD.sub("_", name).strip("_") or "value"


def _put(out: dict, name: str, value: Any) -> None:
    """Put ``value`` into ``out`` under ``name``, flattening mappings and lists as the
    module docstring says."""
    if isinstance(value, dict):
        for k, v in value.items():
            _put(out, f"{name}_{k}", v)
    elif isinstance(value, (list, tuple)):
        if name.endswith("_s") and len(value) == 2 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            stem = name[:-2]
            out[column_name(f"{stem}_low_s")] = float(value[0])
            out[column_name(f"{stem}_high_s")] = float(value[1])
        else:
            out[column_name(name)] = json.dumps(value, separators=(",", ":"))
    else:
        out[column_name(name)] = value


def flatten_metrics(data: dict) -> dict[str, Any]:
    """Flat {column: scalar} of a result's JSON (see the module docstring)."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        if key in DROPPED:
            continue
        _put(out, RENAMED.get(key, key), value)
    return out
