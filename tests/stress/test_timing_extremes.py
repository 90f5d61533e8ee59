"""Numerical stress of the timing model: extreme sizes, picosecond cycles, 10^9 rays."""

from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from dse.api import simulate
from dse.config import load_machine
from dse.machine import machine_timing, vcp_depth
from dse.tiers.analytic import simulate_analytic


def _cfg(**over):
    return load_machine(None, [(k.replace("__", "."), v) for k, v in over.items()])


def test_a_billion_rays_at_picosecond_cycles_keep_exact_integer_time():
    # No span set-ups: the RDP costs its 1 ps set-up per ray only.
    cfg = _cfg(memory__cycle_ns=0.001, rdp__ray_setup_ns=0.001, lut__latency_ns=0.001,
               vcp__node_latency_ns=0.001, sp__pixel_ns=0.001, rdp__span_setup_ns=0)
    t = machine_timing(cfg)
    assert t.unit("pvm").interval_ps == 1
    r = simulate_analytic(t, pixels=10**9, dispatched=10**9)
    assert isinstance(r.frame_time_ps, int)
    assert r.frame_time_ps == (10**9 - 1) * 1 + t.latency_ps
    slow = machine_timing(_cfg(memory__cycle_ns=1e6, rdp__span_setup_ns=0))   # 10^9 rays = 11.6 days
    big = simulate_analytic(slow, pixels=10**9, dispatched=10**9)
    assert big.frame_time_ps == (10**9 - 1) * 10**9 + slow.latency_ps
    assert big.to_json()["frame_time_s"] == pytest.approx(1e6, rel=1e-9)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 7, 63, 64, 65, 100, 511, 513, 1000, 2047, 2048])
def test_vcp_tree_depth_for_any_n(n):
    cfg = _cfg(volume__n=n, screen__width=3, screen__height=2, rdp__culling=False)
    t = machine_timing(cfg)
    assert t.vcp_levels == (n - 1).bit_length()
    assert 2 ** t.vcp_levels >= n > (2 ** (t.vcp_levels - 1) if t.vcp_levels else 0)
    ev = simulate(cfg, fidelity="event")
    an = simulate(cfg, fidelity="analytic")
    assert ev.frame_time_ps == an.frame_time_ps > 0


@pytest.mark.parametrize("w, h", [(1, 1), (1, 4096), (4096, 1), (7, 3)])
def test_odd_screens(w, h):
    cfg = _cfg(screen__width=w, screen__height=h, rdp__culling=False)
    r = simulate(cfg, fidelity="analytic")
    assert r.rays_dispatched == w * h


@pytest.mark.slow
def test_4096_square_screen_timing():
    cfg = _cfg(screen__width=4096, screen__height=4096)
    r = simulate(cfg, fidelity="analytic")
    assert 0 < r.rays_dispatched < 4096 * 4096
    assert r.frame_time_ps == (r.rays_dispatched - 1) * 100_000 + r.latency_ps


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 2048), nodes_div=st.integers(1, 64), arity=st.sampled_from([2, 3, 4, 8]))
def test_latency_and_interval_limits(n, nodes_div, arity):
    nodes = max(1, n // nodes_div)
    cfg = _cfg(volume__n=n, vmu__nodes=nodes, vcp__arity=arity)
    t = machine_timing(cfg)
    assert t.pvm_cycles_per_ray == -(-n // nodes)
    assert t.vcp_levels == vcp_depth(nodes, arity)
    assert arity ** t.vcp_levels >= nodes
    # more memory cycles per ray never make a ray faster
    assert t.unit("pvm").interval_ps == t.pvm_cycles_per_ray * 100_000


def test_monotone_in_every_unit_time():
    base = simulate(_cfg(screen__width=16, screen__height=16), fidelity="event").frame_time_ps
    for key in ("memory__cycle_ns", "rdp__ray_setup_ns", "lut__latency_ns",
                "vcp__node_latency_ns", "sp__pixel_ns"):
        slower = simulate(_cfg(screen__width=16, screen__height=16, **{key: 400}),
                          fidelity="event").frame_time_ps
        assert slower > base, key
