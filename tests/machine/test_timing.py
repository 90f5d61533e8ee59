"""The machine's timing: event model against closed form, the paper's figures, properties."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from dse.api import ray_stream, resolve_geometry, simulate
from dse.config import load_machine, load_scene
from dse.geometry import Camera, count_dispatched
from dse.machine import full_stream, machine_timing, stream_from_mask, vcp_depth
from dse.tiers.event import simulate_event
from dse.tiers.analytic import simulate_analytic

PAPER = Path(__file__).resolve().parents[2] / "models" / "akashi92.yaml"
#: The RDP at no cost beyond its ray set-ups (spans with free span set-ups): what the
#: tests of the memory-bound formulas below assume.
FREE = {"rdp__span_setup_ns": 0}


def _event_and_analytic(cfg, scene=None):
    return simulate(cfg, scene, fidelity="event"), simulate(cfg, scene, fidelity="analytic")


def test_full_screen_frame_is_26_2144_ms_plus_latency():
    cfg = load_machine(PAPER, [("rdp.culling", False)])
    r = simulate(cfg, fidelity="event")
    assert r.rays_dispatched == 262144
    assert 0.0262144 <= r.frame_time_s <= 0.0262164
    assert r.frame_time_ps == (262144 - 1) * 100_000 + r.latency_ps
    assert r.bottleneck == "pvm"


def test_oblique_scene_frame_is_dispatched_rays_times_cycle_plus_latency(make_machine, scenes_dir):
    scene = load_scene(scenes_dir / "close-oblique.yaml")
    cfg = make_machine(screen__width=160, screen__height=120, **FREE)
    r = simulate(cfg, scene, fidelity="event")
    c = scene.camera
    independent = count_dispatched(Camera.look(c.eye, c.look_at, c.up, c.fov_deg), 160, 120,
                                   scene.volume.dims)
    assert 0 < r.rays_dispatched == independent < 160 * 120
    assert r.frame_time_ps == (independent - 1) * 100_000 + r.latency_ps


def test_latency_is_the_sum_of_unit_latencies(make_machine):
    cfg = make_machine()
    t = machine_timing(cfg)
    # RDP 50 + PVM 100 + LUT 35 + VCP 9 levels x 80 + SP 50 (ns)
    assert t.latency_ps == (50 + 100 + 35 + 9 * 80 + 50) * 1000


def test_halving_the_memory_cycle_halves_the_full_screen_frame(make_machine):
    base = simulate(make_machine(rdp__culling=False, screen__width=64, screen__height=64),
                    fidelity="event")
    fast = simulate(make_machine(rdp__culling=False, screen__width=64, screen__height=64,
                            memory__cycle_ns=50, vcp__node_latency_ns=50), fidelity="event")
    # steady state: one ray per memory cycle; only the latency differs
    assert (fast.frame_time_ps - fast.latency_ps) * 2 == base.frame_time_ps - base.latency_ps
    assert fast.frame_time_s == pytest.approx(base.frame_time_s / 2, rel=2e-3)


def test_slow_vcp_node_becomes_the_bottleneck_and_pipelining_cures_it(make_machine):
    slow = simulate(make_machine(vcp__node_latency_ns=250, screen__width=64, screen__height=64,
                            **FREE), fidelity="event")
    assert slow.bottleneck == "vcp"
    assert slow.initiation_interval_ps == 250_000
    piped = simulate(make_machine(vcp__node_latency_ns=250, vcp__node_pipeline_stages=3,
                             screen__width=64, screen__height=64, **FREE), fidelity="event")
    assert piped.bottleneck == "pvm"
    assert piped.initiation_interval_ps == 100_000
    assert piped.latency_ps == slow.latency_ps       # pipelining keeps the depth's latency


def test_fewer_nodes_than_planes_costs_ceil_n_over_nodes_cycles(make_machine):
    t = machine_timing(make_machine(volume__n=256, vmu__nodes=32))
    assert t.pvm_cycles_per_ray == 8
    assert t.unit("pvm").interval_ps == 8 * 100_000
    r = simulate(make_machine(volume__n=256, vmu__nodes=32, screen__width=32, screen__height=32),
                 fidelity="event")
    assert r.initiation_interval_ps == 800_000 and r.bottleneck == "pvm"
    assert machine_timing(make_machine(volume__n=100, vmu__nodes=32)).pvm_cycles_per_ray == 4


def test_continuous_model_needs_four_reads_unless_banks_are_split(make_machine):
    assert machine_timing(make_machine(vmu__interpolation="continuous")).pvm_cycles_per_ray == 4
    assert machine_timing(make_machine(vmu__interpolation="continuous",
                                  vmu__split_banks=True)).pvm_cycles_per_ray == 1


def test_one_pixel_screen_frame_equals_one_rays_latency(make_machine):
    for over in ({}, {"vcp__node_latency_ns": 300}, {"volume__n": 64}):
        r = simulate(make_machine(screen__width=1, screen__height=1, **over, **FREE),
                     fidelity="event")
        assert r.rays_dispatched == 1
        assert r.frame_time_ps == r.latency_ps == machine_timing(make_machine(**over)).latency_ps
        # With spans the RDP first sets up the one row's span (100 ns by default).
        spans = simulate(make_machine(screen__width=1, screen__height=1, **over), fidelity="event")
        assert spans.frame_time_ps == r.frame_time_ps + 100_000


def test_n512_latency_exceeds_n256_by_exactly_one_vcp_level(make_machine):
    big = simulate(make_machine(screen__width=1, screen__height=1), fidelity="event")
    small = simulate(make_machine(volume__n=256, screen__width=1, screen__height=1),
                     fidelity="event")
    assert big.latency_ps - small.latency_ps == 80_000


def test_vcp_depth_is_exact_for_powers_and_pads_others():
    assert [vcp_depth(k) for k in (1, 2, 3, 4, 5, 255, 256, 257, 512)] == [0, 1, 2, 2, 3, 8, 8, 9, 9]
    assert vcp_depth(64, 4) == 3 and vcp_depth(65, 4) == 4


def test_volume_load_before_the_frame(make_machine):
    cfg = make_machine(host__load_volume=True, volume__n=64, screen__width=8, screen__height=8,
                  **FREE)
    r = simulate(cfg, fidelity="event")
    load_ps = 3 * 64 ** 3 * 1_000_000 // 10      # 3 copies at 10 MB/s
    assert r.load_ps == load_ps
    no_load = simulate(make_machine(volume__n=64, screen__width=8, screen__height=8, **FREE),
                       fidelity="event")
    assert r.frame_time_ps == no_load.frame_time_ps + load_ps
    assert simulate(cfg, fidelity="analytic").frame_time_ps == r.frame_time_ps


def test_no_dispatched_ray_gives_an_empty_frame(make_machine, scenes_dir):
    cfg = make_machine(screen__width=4, screen__height=4)
    scene = load_scene(scenes_dir / "axis-front.yaml").model_copy(
        update={"camera": load_scene(scenes_dir / "axis-front.yaml").camera.model_copy(
            update={"look_at": (255.5, -5000.0, 255.5)})})
    r = simulate(cfg, scene, fidelity="event")
    # No ray; the RDP still sets up the 4 rows' (empty) spans: 4 x 100 ns.
    assert r.rays_dispatched == 0 and r.frame_time_ps == 4 * 100_000
    pixels = simulate(make_machine(screen__width=4, screen__height=4, rdp__cull_mode="pixels",
                              rdp__pixel_test_ns=0), scene, fidelity="event")
    assert pixels.rays_dispatched == 0 and pixels.frame_time_ps == 0


def test_event_statistics_are_consistent(make_machine):
    r = simulate(make_machine(screen__width=48, screen__height=48, vcp__node_latency_ns=150),
                 fidelity="event")
    u = r.utilization()
    assert u["vcp"] == pytest.approx(r.rays_dispatched * 150_000 / r.frame_time_ps)
    assert all(0 <= v <= 1 for v in u.values())
    assert r.units["pvm"].rays == r.rays_dispatched
    # the RDP is faster than the VCP: it fills the FIFOs and waits
    assert r.units["rdp"].blocked_ps > 0
    assert r.fifo_max_occupancy["rdp->pvm"] <= 4
    assert r.ray_latency_max_ps >= r.latency_ps


configs = st.fixed_dictionaries({
    "memory.cycle_ns": st.sampled_from([10, 25, 50, 100, 150, 190, 333.3]),
    "vcp.node_latency_ns": st.sampled_from([20, 80, 150, 250]),
    "vcp.node_pipeline_stages": st.integers(1, 4),
    "vcp.arity": st.sampled_from([2, 4]),
    "volume.n": st.sampled_from([1, 7, 64, 100, 256]),
    "vmu.interpolation": st.sampled_from(["discrete", "continuous"]),
    "lut.latency_ns": st.sampled_from([0, 35, 120]),
    "lut.pipeline_stages": st.integers(1, 3),
    "sp.pixel_ns": st.sampled_from([0, 50, 130]),
    "rdp.ray_setup_ns": st.sampled_from([0, 50, 170]),
    "rdp.culling": st.booleans(),
    "rdp.span_setup_ns": st.just(0),
    "fifo.rdp_pvm": st.integers(1, 5),
    "fifo.pvm_lut": st.integers(1, 5),
    "fifo.lut_vcp": st.integers(1, 5),
    "fifo.vcp_sp": st.integers(1, 5),
    "screen.width": st.integers(1, 24),
    "screen.height": st.integers(1, 24),
})


@settings(max_examples=80, deadline=None)
@given(over=configs)
def test_event_and_closed_form_agree_without_contention(over):
    cfg = load_machine(None, list(over.items()))
    ev, an = _event_and_analytic(cfg)
    assert ev.rays_dispatched == an.rays_dispatched
    assert ev.frame_time_ps == pytest.approx(an.frame_time_ps, rel=1e-9, abs=0)
    assert ev.latency_ps == an.latency_ps


@settings(max_examples=25, deadline=None)
@given(over=configs, bigger=st.sampled_from([1.01, 1.5, 2.0, 7.0]))
def test_frame_time_never_falls_when_the_memory_cycle_grows(over, bigger):
    cfg = load_machine(None, list(over.items()))
    slower = load_machine(None, list({**over, "memory.cycle_ns": over["memory.cycle_ns"] * bigger}.items()))
    assert simulate(slower, fidelity="event").frame_time_ps >= simulate(cfg, fidelity="event").frame_time_ps


@settings(max_examples=25, deadline=None)
@given(over=configs)
def test_culling_never_makes_the_frame_longer(over):
    on = load_machine(None, list({**over, "rdp.culling": True}.items()))
    off = load_machine(None, list({**over, "rdp.culling": False}.items()))
    assert simulate(on, fidelity="event").frame_time_ps <= simulate(off, fidelity="event").frame_time_ps


@settings(max_examples=25, deadline=None)
@given(over=configs, span=st.sampled_from([10, 100, 400]))
def test_culling_by_spans_costs_at_most_the_span_set_ups(over, span):
    # Spans may lose to no culling when nothing is culled, by at most one set-up per row.
    over = {**over, "rdp.span_setup_ns": span}
    on = load_machine(None, list({**over, "rdp.culling": True}.items()))
    off = load_machine(None, list({**over, "rdp.culling": False}.items()))
    rows = over["screen.height"]
    assert simulate(on, fidelity="event").frame_time_ps \
        <= simulate(off, fidelity="event").frame_time_ps + rows * span * 1000


@settings(max_examples=25, deadline=None)
@given(over=configs, seed=st.integers(0, 2**32 - 1))
def test_frame_time_grows_with_the_number_of_dispatched_rays(over, seed):
    cfg = load_machine(None, list(over.items()))
    timing = machine_timing(cfg)
    rng = np.random.default_rng(seed)
    mask = rng.random(300) < 0.5
    more = mask | (rng.random(300) < 0.3)
    if more.sum() == mask.sum():
        return
    a = simulate_event(timing, stream_from_mask(mask)).frame_time_ps
    b = simulate_event(timing, stream_from_mask(more)).frame_time_ps
    assert b > a


def test_event_model_runs_on_simpy_unchanged_with_identical_results(make_machine):
    simpy = pytest.importorskip("simpy")
    cfg = make_machine(screen__width=32, screen__height=32, vcp__node_latency_ns=170,
                       fifo__lut_vcp=1)
    timing = machine_timing(cfg)
    stream = ray_stream(cfg, resolve_geometry(cfg, None))
    ours = simulate_event(timing, stream)
    theirs = simulate_event(timing, stream, kernel=simpy)
    assert ours.frame_time_ps == theirs.frame_time_ps
    assert ours.units == theirs.units
    assert ours.fifo_max_occupancy == theirs.fifo_max_occupancy
    assert ours.ray_latency_mean_ps == theirs.ray_latency_mean_ps


def test_analytic_tier_needs_only_counts(make_machine):
    cfg = make_machine()
    t = machine_timing(cfg)
    a = simulate_analytic(t, pixels=262144, dispatched=262144)
    b = simulate_analytic(t, full_stream(262144))
    assert a.frame_time_ps == b.frame_time_ps


def test_timing_never_reads_voxels(tmp_path, monkeypatch, make_machine):
    """A scene given by a volume file needs only its header for timing."""
    import dse.io.volume_header as vh
    calls = []
    monkeypatch.setattr(vh, "volume_dims_from_header",
                        lambda p, s, key="volume.path": calls.append(p) or (32, 32, 32))
    scene = tmp_path / "s.yaml"
    scene.write_text("camera: {eye: [58, -26, 41], look_at: [15.5, 15.5, 15.5]}\n"
                     "volume: {path: does-not-exist.vti}\n")
    r = simulate(make_machine(volume__n=32, screen__width=8, screen__height=8), load_scene(scene),
                 fidelity="analytic", base_dir=tmp_path)
    assert calls and r.rays_dispatched > 0


def test_vector1_header_dims_are_read_without_voxels(data_dir):
    from dse.io.volume_header import volume_dims_from_header
    assert volume_dims_from_header(data_dir / "vectors" / "vector1.vti", "x") == (32, 32, 32)
