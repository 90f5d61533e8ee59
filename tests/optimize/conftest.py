"""Fixtures of the search tests (``small_search`` and ``write_search`` come from
``tests/conftest.py``): the small search's 24 designs as a grid sweep, and a checked text edit."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def search_grid(models_dir) -> str:
    """The 24 design points of ``small_search`` as a grid sweep."""
    return f"""
schema_version: 1
model: {models_dir / 'akashi92.yaml'}
axes:
  memory.cycle_ns: [25, 50, 100]
  vmu.nodes: [4, 8, 16, 32]
  vcp.node_pipeline_stages: [1, 2]
derived:
  memory.part: null   # a technology axis, not a chip (docs/cost.md)
  volume.n: 32
fidelity: analytic
"""


@pytest.fixture(scope="session")
def replace_once():
    """``replace_once(text, old, new)``: ``text`` with ``old`` replaced, which it must hold
    (so a test never edits a search file into itself unnoticed)."""
    def replace(text: str, old: str, new: str) -> str:
        assert old in text
        return text.replace(old, new)
    return replace
