"""The shape of a VCP tree and of a folded VMU: pure integer arithmetic on counts.

The lowest layer of ``dse.machine``: it imports nothing from the package, so the
hardware counts (``dse.machine.hardware``) and the unit timing
(``dse.machine.timing``) can both use it without importing each other.
"""

from __future__ import annotations

__all__ = ["vcp_depth", "vcp_tree_nodes", "passes"]


def vcp_depth(leaves: int, arity: int = 2) -> int:
    """Levels of a VCP tree over ``leaves`` inputs: ceil(log_arity(leaves)), 0 for one leaf.

    Computed with integers (no floating-point log) so that exact powers never
    round up.  A leaf count that is not a power of the arity gets the next
    level up: a tree padded with transparent (alpha = 1, K = 0) leaves.
    """
    depth, span = 0, 1
    while span < leaves:
        span *= arity
        depth += 1
    return depth


def vcp_tree_nodes(leaves: int, arity: int = 2) -> int:
    """Nodes of a tree with ``arity`` children per node over ``leaves`` inputs."""
    total, width = 0, leaves
    while width > 1:
        width = -(-width // arity)
        total += width
    return total


def passes(n: int, nodes: int) -> int:
    """Passes of a folded VMU: ceil(n / nodes) planes per node and ray (1 when unfolded).

    Node i holds the planes i, i + nodes, i + 2 nodes, ...; pass k of a ray reads
    the planes k nodes ... (k + 1) nodes - 1 (docs/machine-model.md, "Folded nodes").
    """
    return -(-n // nodes)
