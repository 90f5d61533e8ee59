"""The kernel benchmark's helpers (dse/bench/kernel.py): both kernels
agree, and the rows take medians and refuse disagreeing runs.  No test
asserts on speed."""

from __future__ import annotations

import pytest

pytest.importorskip("simpy")

from dse.bench.kernel import _alternate, _row, bench_machine, compare_kernels  # noqa: E402


def test_compare_kernels_counts_equal_events():
    r = compare_kernels(n_jobs=50, stages=3, repeats=1)
    assert r["simpy"]["events"] == r["dse.sim"]["events"] > 0
    assert r["simpy"]["end_time"] == r["dse.sim"]["end_time"]
    assert r["ratio"] > 0  # no assertion on speed: that is for benchmarks


def test_bench_rows_check_agreement_and_take_medians():
    row = bench_machine(repeats=2, width=16)
    assert row["runs"] == 2 and row["simpy_s"] > 0 and row["dse_sim_s"] > 0
    a, b = _alternate(lambda: (3.0, "x"), lambda: (1.0, "x"), 3)
    assert _row("m", a, b, "out")["ratio"] == 3.0
    with pytest.raises(RuntimeError, match="disagree on out"):
        _row("m", [(1.0, "x")], [(1.0, "y")], "out")
