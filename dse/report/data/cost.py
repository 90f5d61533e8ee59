"""Hardware cost measures of a machine config: what a design point would take to build.

The model has no price list, so cost is counted in parts that grow with the
design:

* ``memory_bytes``: the volume memory, every copy stored (``memory.copies``
  x n³ x ``volume.voxel_bytes``; the paper's machine keeps 3 copies, one per
  principal axis, 3 x 512³ bytes = 384 MiB);
* ``vmu_nodes``: VMU nodes (one memory bank set and RALU each);
* ``vcp_nodes``: nodes of the VCP tree over the VMU nodes' voxel streams,
  ceil(width / arity) per level up to the root (``leaves - 1`` for a binary
  tree over a power of two; a padded tree otherwise, as the timing assumes);
* ``luts``: c/alpha look-up tables, one per voxel stream (per VMU node).

The simulator's own count (``dse.machine.hardware``, which also knows several
pipelines, volume buffers and the skewed memory) is used when this
installation has it, and a result that already carries ``memory_bytes`` or
``cost_*`` columns is used as it is: :func:`point_cost` prefers stored values
to recomputed ones.
"""

from __future__ import annotations

import json
from typing import Any, Mapping, Optional

__all__ = ["COST_MEASURES", "vcp_nodes", "machine_cost", "point_cost"]

#: (key, label with unit) of every measure, in the order reports show them.
COST_MEASURES = (("memory_bytes", "volume memory (MiB, all copies)"),
                 ("vmu_nodes", "VMU nodes"),
                 ("vcp_nodes", "VCP nodes"),
                 ("luts", "c/α LUTs"))


def vcp_nodes(leaves: int, arity: int = 2) -> int:
    """Nodes of a tree with ``arity`` children per node over ``leaves`` inputs.

    ceil(width / arity) nodes per level up to the root (``leaves - 1`` for a
    binary tree over a power of two), the same count as
    ``dse.machine.hardware``: a tree over a leaf count that is not a power of
    the arity is padded, as its timing is (``machine.timing.vcp_depth``).
    """
    total, width = 0, leaves
    while width > 1:
        width = -(-width // arity)
        total += width
    return total


def machine_cost(config: Mapping[str, Any]) -> dict[str, int]:
    """The cost measures of a resolved machine config (a dict, as stored in a sweep).

    Counted here, then replaced by the simulator's own count
    (``dse.machine.hardware``) for every measure it gives, when this
    installation has it and the config validates.
    """
    vol = config.get("volume", {})
    n = int(vol.get("n", 512))
    voxel = int(vol.get("voxel_bytes", 1))
    copies = int(config.get("memory", {}).get("copies", 3))
    nodes = config.get("vmu", {}).get("nodes") or n
    arity = int(config.get("vcp", {}).get("arity", 2))
    out = {"memory_bytes": copies * n ** 3 * voxel, "vmu_nodes": int(nodes),
           "vcp_nodes": vcp_nodes(int(nodes), arity), "luts": int(nodes)}
    out.update(_simulator_cost(config) or {})
    return out


def _simulator_cost(config: Mapping[str, Any]) -> Optional[dict[str, int]]:
    try:
        from ...config.machine import MachineConfig
        from ...machine.hardware import hardware_cost
        cfg = MachineConfig.model_validate(dict(config))
        full = dict(hardware_cost(cfg))
        if "memory_bytes" not in full:
            from ...machine.hardware import memory_bytes
            full["memory_bytes"] = memory_bytes(cfg)
    except (ImportError, ValueError, TypeError, AttributeError):
        return None
    return {k: int(full[k]) for k, _ in COST_MEASURES if k in full}


def point_cost(row: Mapping[str, Any]) -> dict[str, int]:
    """Cost of a stored sweep row: its own cost columns where present, else computed."""
    out = machine_cost(json.loads(row["config_json"]))
    for key, _ in COST_MEASURES:
        for col in (key, f"cost_{key}"):
            v = row.get(col)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                out[key] = v
    for col, v in row.items():
        # Further cost figures of the simulator (a total, a price): shown as they are.
        if (col == "cost" or col.startswith("cost_")) and col[5:] not in out \
                and isinstance(v, (int, float)) and not isinstance(v, bool):
            out[col] = v
    return out
