"""A sweep's axes, constants and derived keys, told apart from the stored rows alone."""

from __future__ import annotations

import numpy as np

from dse.report.data.results import find_axes


def test_axes_constants_and_derived_keys_are_told_apart(grid_rows):
    axes, constants, derived = find_axes(grid_rows, ["memory.cycle_ns", "vcp.arity",
                                                     "vmu.nodes", "lut.latency_ns"], {})
    assert [a.key for a in axes] == ["memory.cycle_ns", "vcp.arity"]
    assert constants == {"vmu.nodes": 512}
    assert derived == {"lut.latency_ns": "memory.cycle_ns"}
    assert axes[0].derived == ("lut.latency_ns",)


def test_independent_random_columns_stay_axes_but_monotone_ones_follow():
    rng = np.random.default_rng(5)
    a, b = rng.random(30), rng.random(30)
    rows = [{"scene": "standard", "scene_index": 0, "x.a": float(u), "x.b": float(v),
             "x.c": 2 * float(u)} for u, v in zip(a, b)]
    axes, _, derived = find_axes(rows, ["x.a", "x.b", "x.c"], {})
    assert [ax.key for ax in axes] == ["x.a", "x.b"] and derived == {"x.c": "x.a"}
    assert axes[0].continuous
