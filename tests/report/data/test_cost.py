"""A point's cost is the model's: stored columns first, else the model's own count; the
front of speed against cost is the optimizer's non-dominated set."""

from __future__ import annotations

import json

from dse.report.data.cost import point_cost, speed_cost_front


def _row(cfg, **columns) -> dict:
    return {"config_json": json.dumps(cfg.model_dump(mode="json")), **columns}


def test_a_row_without_cost_columns_is_counted_by_the_model(make_machine):
    c = point_cost(_row(make_machine(volume__n=512)))
    assert c == {"memory_bytes": 3 * 512 ** 3, "vmu_nodes": 512, "vcp_nodes": 511, "luts": 512}
    c = point_cost(_row(make_machine(volume__n=128, memory__copies=1, volume__voxel_bytes=2,
                                     vmu__nodes=32, vcp__arity=4)))
    # A 4-ary tree over 32 leaves has 8 + 2 + 1 nodes; 32 nodes under n = 128 fold, so the
    # pass accumulator adds one (docs/machine-model.md, "Folded nodes").
    assert c == {"memory_bytes": 128 ** 3 * 2, "vmu_nodes": 32, "vcp_nodes": 8 + 2 + 1 + 1,
                 "luts": 32}


def test_stored_cost_columns_win_over_the_model(make_machine):
    c = point_cost(_row(make_machine(), memory_bytes=7, cost_vcp_nodes=5, cost_total=12.5))
    assert c["memory_bytes"] == 7 and c["vcp_nodes"] == 5 and c["luts"] == 512
    assert c["cost_total"] == 12.5


def test_a_stored_result_row_carries_the_models_cost(make_machine):
    from dse.api import simulate
    from dse.sweep.metrics import flatten_metrics
    cfg = make_machine(volume__n=64, screen__width=16, screen__height=16)
    row = _row(cfg, **flatten_metrics(simulate(cfg, fidelity="analytic").to_json()))
    stored = point_cost(row)
    assert stored == point_cost(_row(cfg)) | {k: v for k, v in stored.items()
                                              if k.startswith("cost_")}
    assert stored["cost_memory_banks"] == 3 * 64


def test_the_speed_cost_front_keeps_the_non_dominated_points_in_time_order():
    times = [3.0, 1.0, 2.0, 2.0, 4.0, 1.0]
    costs = [1.0, 5.0, 2.0, 3.0, 0.5, 5.0]
    assert speed_cost_front(times, costs) == [1, 2, 0, 4]
