"""Rows of a small grid the data tests share."""

from __future__ import annotations

import pytest


@pytest.fixture
def grid_rows() -> list[dict]:
    """Stored rows of a 3 x 2 grid: T = 1e-4 x memory.cycle_ns, vcp.arity irrelevant,
    vmu.nodes constant and lut.latency_ns derived from the memory cycle."""
    rows = []
    for i, x in enumerate((25.0, 50.0, 100.0)):
        for j, y in enumerate((1, 4)):
            rows.append({"point_index": 2 * i + j, "status": "done", "scene": "standard",
                         "scene_index": 0, "frame_time_s": 1e-4 * x, "memory.cycle_ns": x,
                         "vcp.arity": y, "vmu.nodes": 512, "lut.latency_ns": 10 * x,
                         "config_hash": f"h{i}{j}", "seed": 0, "wall_s": 0.0,
                         "tool_version": "t", "config_json": "{}", "bottleneck": "pvm"})
    return rows
