"""Several ray pipelines (pvm.count), fed by one RDP or one RDP each."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from dse.api import simulate
from dse.errors import InputError
from dse.machine import machine_timing, stream_from_mask
from dse.tiers.event import simulate_event
from dse.machine.lanes import lane_plan
from dse.tiers.analytic import simulate_analytic
from dse.tiers.vector import simulate_vector

NS = 1000


def test_one_rdp_deals_rays_round_robin_each_frame():
    s = stream_from_mask(np.array([1, 0, 1, 1, 0, 0, 1, 1, 1], bool))
    plan = lane_plan(s, 3, 1)
    assert plan.lane.tolist() == [0, 1, 2, 0, 1, 2]
    assert plan.gaps.tolist() == s.gaps.tolist() and plan.trailing.tolist() == [0]


def test_k_rdps_test_interleaved_pixels():
    mask = np.array([1, 0, 1, 1, 0, 0, 1, 1, 1, 0, 0], bool)
    s = stream_from_mask(mask)
    plan = lane_plan(s, 2, 2)
    pos = np.flatnonzero(mask)
    assert plan.lane.tolist() == (pos % 2).tolist()
    for r in range(2):
        mine = np.arange(mask.size)[np.arange(mask.size) % 2 == r]
        assert plan.pixels[r] == mine.size
        idx = plan.rdp_rays(r)
        # Each RDP tests all its own pixels, no other: its gaps and trailing add up.
        assert plan.gaps[idx].sum() + plan.trailing[r] == mine.size
    # A piece starting at an odd pixel keeps each pixel with its RDP.
    piece = dataclasses.replace(stream_from_mask(mask[3:]), first_pixel=3)
    assert lane_plan(piece, 2, 2).lane.tolist() == (pos[pos >= 3] % 2).tolist()


def test_two_pipelines_halve_the_memory_bound_frame_and_more_wait_for_the_rdp(make_machine):
    over = dict(volume__n=64, screen__width=32, screen__height=32, rdp__culling=False)
    one = simulate(make_machine(**over), fidelity="vector")
    two = simulate(make_machine(pvm__count=2, **over), fidelity="vector")
    d = 32 * 32
    # One pipeline: a ray per memory cycle (100 ns); two: a ray per RDP set-up (50 ns).
    assert one.frame_time_ps == (d - 1) * 100 * NS + one.latency_ps
    # Two: each memory still busy all the time, the RDP and SP (50 ns) just keep up.
    assert abs(two.frame_time_ps - d * 50 * NS) < 2000 * NS
    assert two.utilization()["pvm"] == pytest.approx(1.0, abs=0.02)
    assert two.bottleneck == "rdp"           # ties with the PVM and SP go upstream
    # Four: the memories idle half the time behind the RDP; the frame does not improve.
    four = simulate(make_machine(pvm__count=4, **over), fidelity="vector")
    assert four.frame_time_ps == two.frame_time_ps and four.bottleneck == "rdp"
    assert four.utilization()["pvm"] == pytest.approx(0.5, abs=0.02)
    assert four.memory_bytes == 2 * two.memory_bytes == 4 * one.memory_bytes
    assert four.units["pvm"].instances == 4 and four.to_json()["units"]["pvm"]["instances"] == 4


def test_an_rdp_per_pipeline_moves_the_limit_to_the_sp(make_machine):
    over = dict(volume__n=64, screen__width=32, screen__height=32, rdp__culling=False,
                pvm__count=4)
    one_rdp = simulate(make_machine(**over), fidelity="vector")
    four = simulate(make_machine(rdp__count=4, **over), fidelity="vector")
    assert one_rdp.bottleneck == "rdp"        # ties with the SP go upstream
    assert four.bottleneck == "sp"
    assert four.utilization()["rdp"] == pytest.approx(0.25, abs=0.01)
    assert four.cost["rdps"] == 4 and four.cost["pipelines"] == 4


def test_each_pipeline_loads_its_own_copy_unless_broadcast(make_machine):
    base = dict(volume__n=16, host__load_volume=True, host__link_mb_per_s=1.0)
    one = machine_timing(make_machine(**base))
    three = machine_timing(make_machine(pvm__count=3, **base))
    bc = machine_timing(make_machine(pvm__count=3, host__broadcast=True, **base))
    assert three.load_ps == 3 * one.load_ps and bc.load_ps * 3 == one.load_ps


def test_rdp_count_must_be_one_or_the_pipeline_count(make_machine):
    with pytest.raises(InputError) as ei:
        make_machine(pvm__count=4, rdp__count=2)
    assert "rdp.count" in str(ei.value) and "must be 1 or pvm.count = 4" in str(ei.value)


def test_analytic_with_pipelines_is_a_lower_bound(make_machine):
    cfg = make_machine(volume__n=16, screen__width=20, screen__height=20, pvm__count=3,
                  memory__cycle_ns=300)
    s = stream_from_mask(np.random.default_rng(1).random(400) < 0.6)
    t = machine_timing(cfg)
    an, ev = simulate_analytic(t, s), simulate_event(t, s)
    assert an.why.startswith("approximate") and "lower bound" in an.why
    assert an.frame_time_ps <= ev.frame_time_ps


lanes_cfg = st.fixed_dictionaries({
    "pvm.count": st.integers(1, 4),
    "rdp.shared": st.booleans(),
    "memory.cycle_ns": st.sampled_from([25, 100, 150]),
    "rdp.pixel_test_ns": st.sampled_from([0, 10, 40]),
    "rdp.cull_mode": st.sampled_from(["pixels", "spans"]),
    "rdp.ray_setup_ns": st.sampled_from([0, 50, 170]),
    "sp.pixel_ns": st.sampled_from([20, 50, 130]),
    "vcp.node_pipeline_stages": st.integers(1, 3),
    "fifo.rdp_pvm": st.integers(1, 3),
    "fifo.pvm_lut": st.integers(1, 3),
    "fifo.vcp_sp": st.integers(1, 3),
    "run.frames": st.sampled_from([1, 2, 3]),
    "sp.frame_filter_ns": st.sampled_from([0, 700]),
    "host.reload_per_frame": st.booleans(),
    "host.overlap": st.booleans(),
    "refresh": st.booleans(),
})


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(over=lanes_cfg, seed=st.integers(0, 2 ** 16), per_ray=st.booleans(),
       density=st.floats(0.0, 1.0), first=st.integers(0, 3))
def test_vector_equals_event_with_pipelines_and_per_ray_costs(over, seed, per_ray, density,
                                                             first, make_machine):
    over = dict(over)
    k = over["pvm.count"]
    over["rdp.count"] = 1 if over.pop("rdp.shared") else k
    if over.pop("refresh"):
        over["memory.refresh_ns"] = 200
        over["memory.refresh_interval_ns"] = 200 + 3 * over["memory.cycle_ns"]
    over.update({"volume.n": 16, "host.link_mb_per_s": 1e6})
    cfg = make_machine(**{key.replace(".", "__"): v for key, v in over.items()})
    rng = np.random.default_rng(seed)
    s = stream_from_mask(rng.random(60) < density)
    if per_ray:
        s = dataclasses.replace(s, pvm_cycles=rng.integers(0, 5, s.dispatched),
                                first_pixel=first)
    t = machine_timing(cfg)
    ev, vec = simulate_event(t, s), simulate_vector(t, s)
    assert vec.frame_time_ps == ev.frame_time_ps
    assert vec.frame_ends_ps == ev.frame_ends_ps
    for name, u in ev.units.items():
        assert (vec.units[name].busy_ps, vec.units[name].blocked_ps) == (u.busy_ps,
                                                                         u.blocked_ps), name
    assert vec.ray_latency_max_ps == ev.ray_latency_max_ps
    for name, occ in ev.fifo_mean_occupancy.items():
        assert vec.fifo_mean_occupancy[name] == pytest.approx(occ, rel=1e-12, abs=1e-12)
    assert vec.bottleneck == ev.bottleneck


def test_lane_plan_refuses_rdps_that_are_neither_one_nor_the_lanes():
    with pytest.raises(ValueError, match="rdps must be 1 or lanes"):
        lane_plan(stream_from_mask(np.ones(4, bool)), 4, 2)


def test_a_fifos_copies_read_as_one_in_scan_order(make_machine):
    from types import SimpleNamespace

    from dse.machine.fifo import LaneFifos
    from dse.machine import run_event
    copies = [SimpleNamespace(depth=4, max_len=m, mean_occupancy=lambda h, m=m: m / 10,
                              store=SimpleNamespace(put_ps=list(v), items=()))
              for m, v in ((2, [10, 30]), (3, [20]))]
    view = LaneFifos("a->b", copies, [0, 1, 0], [0, 0, 1])
    assert view.store.put_ps == [10, 20, 30]
    assert view.max_len == 3 and view.mean_occupancy(1) == pytest.approx(0.5)
    with pytest.raises(AttributeError, match="not a per-ray list"):
        view.store.items
    # An event run with several pipelines shows one FIFO per unit boundary.
    cfg = make_machine(volume__n=16, screen__width=5, screen__height=5, pvm__count=3)
    run = run_event(machine_timing(cfg), stream_from_mask(np.ones(25, bool)))
    assert [f.name for f in run.fifos] == ["rdp->pvm", "pvm->lut", "lut->vcp", "vcp->sp"]
    assert all(len(v) == 3 for v in run.all_fifos.values())


@pytest.mark.parametrize("lanes,cycle_ns", [(3, 160), (3, 200), (2, 250)])
def test_the_sampled_interval_covers_the_exact_frame_with_pipelines(lanes, cycle_ns, make_machine):
    # 3 pipelines and 32-ray windows: the warm-ups must start in the frame's round-robin
    # phase, or every window is off by the same amount (a bias the interval misses).
    from dse.api import ray_stream, resolve_geometry, run_tier
    cfg = make_machine(pvm__count=lanes, memory__cycle_ns=cycle_ns)
    s = ray_stream(cfg, resolve_geometry(cfg, None))
    t = machine_timing(cfg)
    exact = run_tier("vector", t, s).frame_time_ps
    for seed in (1, 2):
        samp = run_tier("sampled", t, s, seed=seed)
        assert samp.extra["rays_simulated"] < s.dispatched / 10
        assert samp.ci_ps[0] <= exact <= samp.ci_ps[1]


def test_the_sampled_tier_simulates_every_ray_with_several_rdps(make_machine):
    from dse.api import ray_stream, resolve_geometry, run_tier
    cfg = make_machine(volume__n=64, screen__width=64, screen__height=64, pvm__count=2,
                  rdp__count=2)
    s = ray_stream(cfg, resolve_geometry(cfg, None))
    t = machine_timing(cfg)
    samp = run_tier("sampled", t, s, seed=1)
    assert samp.frame_time_ps == run_tier("vector", t, s).frame_time_ps
    assert "several RDPs" in samp.why
