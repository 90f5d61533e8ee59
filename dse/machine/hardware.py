"""What a machine config takes to build: volume memory bytes and part counts.

Cost is counted here in parts that grow with the design (the names
``dse.report.data.cost`` reads from a stored result); what they come to in chips, watts
and dollars on real parts is :mod:`dse.cost`'s (docs/cost.md).
``memory_bytes`` is reported beside the part counts (``TimingResult.memory_bytes``),
the others in ``TimingResult.cost``:

* ``memory_bytes``: the volume memory, every copy stored: pvm.count pipelines
  x (memory.copies, 3 for the triplicated planes, 1 for the skewed memory)
  x n^3 x voxel_bytes, twice that with a second volume buffer (``host.overlap``
  with ``host.reload_per_frame``);
* ``vmu_nodes``: VMU nodes, each with its banks and RALU (per pipeline: vmu.nodes);
* ``memory_banks``: independently addressed banks (memory.copies per node: the X, Y
  and Z banks when triplicated, one module when skewed; x 4 with split banks);
* ``luts``: c/alpha tables, one per voxel stream (per VMU node);
* ``vcp_nodes``: nodes of each VCP tree (ceil(leaves / arity) per level up to the root),
  plus the pass accumulator of a folded VMU (vmu.nodes < n: one more node after the root);
* ``vcp_levels``: depth of a tree;
* ``rdps``, ``pipelines``: the units themselves (there is always one SP);
* ``shifter_ports``: a skewed memory needs a barrel shifter between its modules and the
  pipeline's node order (Cube's), one port per module; 0 for the triplicated memory.
"""

from __future__ import annotations

from ..config.machine import MachineConfig
from .tree import passes, vcp_depth, vcp_tree_nodes

__all__ = ["memory_bytes", "volume_buffers", "hardware_cost", "vcp_tree_nodes"]


def volume_buffers(cfg: MachineConfig) -> int:
    """Volume buffers a pipeline holds: 2 with a second buffer (``host.overlap`` with
    ``host.reload_per_frame``), else 1."""
    h = cfg.host
    return 2 if (h.overlap and h.reload_per_frame) else 1


def memory_bytes(cfg: MachineConfig) -> int:
    """Volume memory of ``cfg`` in bytes, every copy and buffer included."""
    n = cfg.volume.n
    return cfg.pvm.count * volume_buffers(cfg) * cfg.memory.copies * n ** 3 * cfg.volume.voxel_bytes


def hardware_cost(cfg: MachineConfig) -> dict[str, int]:
    """Part counts of ``cfg`` (see the module docstring; ``memory_bytes`` is reported
    beside them, not among them); JSON-safe ints."""
    k = cfg.pvm.count
    nodes = cfg.vmu_nodes
    split = 4 if cfg.vmu.split_banks else 1
    banks_per_node = cfg.memory.copies * split     # the skewed memory has one copy
    skewed = cfg.memory.organisation == "skewed"
    return {
        "vmu_nodes": k * nodes,
        "memory_banks": k * nodes * banks_per_node,
        "luts": k * nodes,
        "vcp_nodes": k * (vcp_tree_nodes(nodes, cfg.vcp.arity)
                          + (1 if passes(cfg.volume.n, nodes) > 1 else 0)),
        "vcp_levels": vcp_depth(nodes, cfg.vcp.arity),
        "rdps": cfg.rdp.count,
        "pipelines": k,
        "shifter_ports": k * nodes if skewed else 0,
    }
