"""Which axes move frame time most: variance shares and elasticities from stored points."""

from __future__ import annotations

import numpy as np
import pytest

from dse.report.data.results import results_from_rows
from dse.report.data.sensitivity import bins_of, sensitivities


def test_elasticities_and_variance_shares_from_grid_pairs(grid_rows):
    res = results_from_rows("t", {"value_columns": '["memory.cycle_ns", "vcp.arity"]'},
                            grid_rows)
    sens = sensitivities(res.axes, res.done)
    assert [s.key for s in sens] == ["memory.cycle_ns", "vcp.arity"]
    top, other = sens
    assert top.variance_share == pytest.approx(1.0) and other.variance_share == pytest.approx(0)
    assert top.elasticity == pytest.approx(1.0) and top.method == "pairs (4)"
    assert other.elasticity == pytest.approx(0.0, abs=1e-12)


def test_elasticities_of_a_random_design_come_from_a_log_log_fit():
    rng = np.random.default_rng(2)
    rows = []
    for i in range(40):
        x, y = float(rng.uniform(10, 100)), float(rng.uniform(1, 8))
        rows.append({"point_index": i, "status": "done", "scene": "standard", "scene_index": 0,
                     "frame_time_s": 3e-3 * x ** 0.7 * y ** -0.2, "a.x": x, "a.y": y})
    res = results_from_rows("t", {"value_columns": '["a.x", "a.y"]'}, rows)
    sens = {s.key: s for s in sensitivities(res.axes, res.done)}
    assert sens["a.x"].method == "regression" and sens["a.x"].elasticity == pytest.approx(0.7)
    assert sens["a.y"].elasticity == pytest.approx(-0.2)


def test_equal_count_bins_keep_ties_together():
    assert bins_of([5, 1, 3, 3, 9, 7], 3) == [1, 0, 0, 0, 2, 2]
