"""The shape of a VCP tree: its node count per arity, worked by hand (dse.machine.tree)."""

from __future__ import annotations

import pytest

from dse.machine.tree import vcp_tree_nodes


@pytest.mark.parametrize("leaves, arity, nodes", [
    (512, 2, 511), (64, 2, 63), (512, 4, 128 + 32 + 8 + 2 + 1), (100, 2, 50 + 25 + 13 + 7
    + 4 + 2 + 1), (1, 2, 0), (9, 3, 4)])
def test_vcp_tree_node_counts(leaves, arity, nodes):
    assert vcp_tree_nodes(leaves, arity) == nodes
