"""The traced event model: the same timeline as a plain run, and rays that follow the
pipeline's rules."""

from __future__ import annotations

import numpy as np
import pytest

from dse.geometry.view import resolve_geometry
from dse.machine.dispatch import ray_stream
from dse.machine.timing import machine_timing
from dse.report.data.timeline import trace_window, tracing_kernel
from dse.tiers.event import simulate_event


@pytest.fixture(scope="module")
def paper_stream(make_machine):
    cfg = make_machine(screen__width=96, screen__height=96)
    return cfg, ray_stream(cfg, resolve_geometry(cfg, None))


def test_the_tracing_kernel_gives_the_plain_timeline(paper_stream, make_machine):
    cfg, stream = paper_stream
    timing = machine_timing(make_machine(screen__width=96, screen__height=96,
                                         fifo__rdp_pvm=1, vcp__node_latency_ns=120))
    plain = simulate_event(timing, stream)
    traced = simulate_event(timing, stream, kernel=tracing_kernel())
    assert traced.frame_time_ps == plain.frame_time_ps and traced.units == plain.units
    assert traced.fifo_mean_occupancy == plain.fifo_mean_occupancy


def test_traced_rays_follow_the_pipeline_rules(paper_stream):
    cfg, stream = paper_stream
    timing = machine_timing(cfg)
    w = trace_window(timing, stream, 0, 20)
    assert w.exact and w.count == 20 and [u.name for u in w.units] == \
        ["rdp", "pvm", "lut", "vcp", "sp"]
    for u in w.units:
        assert np.all(u.leave_ps - u.enter_ps >= u.latency_ps)   # a ray stays its latency
        assert np.all(np.diff(u.enter_ps) >= u.interval_ps)     # one ray per interval
    for up, down in zip(w.units, w.units[1:]):
        assert np.all(down.enter_ps >= up.leave_ps)              # FIFO order, causality
    # the first ray goes through the empty pipeline in exactly its latency
    assert int(w.units[-1].leave_ps[0] - w.units[0].enter_ps[0]) == timing.latency_ps
    mid = trace_window(timing, stream, stream.dispatched // 2, 12)
    pvm = mid.units[1]
    assert set(np.diff(pvm.enter_ps).tolist()) == {100_000}     # the bottleneck's rhythm


def test_a_window_far_into_the_frame_is_run_after_a_warm_up(paper_stream, monkeypatch):
    import dse.report.data.timeline as tl
    cfg, stream = paper_stream
    timing = machine_timing(cfg)
    exact = trace_window(timing, stream, 3000, 10)
    monkeypatch.setattr(tl, "DIRECT_LIMIT", 1000)
    warm = tl.trace_window(timing, stream, 3000, 10, warmup=200)
    assert not warm.exact and warm.warmup == 200
    # in the steady state the rays' spacing is the same either way
    for a, b in zip(exact.units, warm.units):
        assert np.diff(a.enter_ps).tolist() == np.diff(b.enter_ps).tolist()
