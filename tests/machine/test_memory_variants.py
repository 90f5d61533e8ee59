"""Fewer nodes than planes, split banks, VCP tree shape, beam order: invariants per variant."""

from __future__ import annotations

import math

import pytest

from dse.api import ray_stream, resolve_geometry, simulate
from dse.config import load_scene
from dse.machine import machine_timing
from dse.tiers.event import simulate_event
from dse.machine.timing import vcp_depth

NS = 1000
FULL = dict(screen__width=24, screen__height=24, rdp__culling=False)


@pytest.mark.parametrize("n,nodes", [(512, 512), (512, 256), (512, 100), (512, 32),
                                     (128, 128), (128, 7), (256, 32)])
def test_time_per_ray_grows_as_ceil_n_over_nodes(n, nodes, make_machine):
    cfg = make_machine(volume__n=n, vmu__nodes=nodes, **FULL)
    t = machine_timing(cfg)
    per = math.ceil(n / nodes)
    assert t.pvm_cycles_per_ray == per
    assert t.unit("pvm").interval_ps == per * 100 * NS
    r = simulate(cfg, fidelity="vector")
    d = 24 * 24
    # Memory-bound full screen: one ray per ceil(n / nodes) memory cycles.
    assert r.frame_time_ps == (d - 1) * per * 100 * NS + t.latency_ps
    assert r.bottleneck == "pvm"
    assert r.cost["vmu_nodes"] == nodes and r.cost["luts"] == nodes


def test_fewer_nodes_shrink_the_tree_and_keep_the_memory(make_machine):
    a = machine_timing(make_machine(volume__n=256))
    b = machine_timing(make_machine(volume__n=256, vmu__nodes=32))
    assert (a.vcp_levels, b.vcp_levels) == (8, 5)
    assert a.memory_bytes == b.memory_bytes == 3 * 256 ** 3


def test_split_banks_bring_the_continuous_model_back_to_one_cycle_per_plane(make_machine):
    disc = machine_timing(make_machine(**FULL))
    cont = machine_timing(make_machine(vmu__interpolation="continuous", **FULL))
    split = machine_timing(make_machine(vmu__interpolation="continuous", vmu__split_banks=True,
                                   **FULL))
    assert (disc.pvm_cycles_per_ray, cont.pvm_cycles_per_ray, split.pvm_cycles_per_ray) \
        == (1, 4, 1)
    rd, rc, rs = (simulate(c, fidelity="vector") for c in (
        make_machine(**FULL), make_machine(vmu__interpolation="continuous", **FULL),
        make_machine(vmu__interpolation="continuous", vmu__split_banks=True, **FULL)))
    assert rs.frame_time_ps == rd.frame_time_ps
    d = 24 * 24
    # Three more cycles for every ray (the first ray's are in its latency).
    assert rc.frame_time_ps - rd.frame_time_ps == d * 3 * 100 * NS
    # Split banks cost banks, not bytes.
    assert rs.memory_bytes == rd.memory_bytes
    assert rs.cost["memory_banks"] == 4 * rd.cost["memory_banks"] == 4 * 3 * 512


def test_split_banks_with_fewer_nodes_still_take_one_cycle_per_plane(make_machine):
    t = machine_timing(make_machine(vmu__interpolation="continuous", vmu__split_banks=True,
                               volume__n=256, vmu__nodes=32))
    assert t.pvm_cycles_per_ray == 8


# Latency of the VCP (80 ns nodes, unpipelined): levels x 80 with one pass; a folded VMU
# (p = ceil(512 / nodes) passes) adds the pass accumulator and the later passes:
# (p - 1) x 80 + (levels + 1) x 80.  100 nodes: p = 6, 5 x 80 + 5 x 80 = 800;
# 64 nodes of arity 4: p = 8, 7 x 80 + 4 x 80 = 880; one node: p = 512, 511 x 80 + 80.
@pytest.mark.parametrize("nodes,arity,levels,latency_ns", [
    (512, 2, 9, 720), (512, 4, 5, 400), (512, 8, 3, 240), (100, 4, 4, 800), (64, 4, 3, 880),
    (1, 2, 0, 40960)])
def test_vcp_depth_and_latency(nodes, arity, levels, latency_ns, make_machine):
    cfg = make_machine(volume__n=512, vmu__nodes=nodes, vcp__arity=arity)
    t = machine_timing(cfg)
    assert t.vcp_levels == levels == vcp_depth(nodes, arity)
    assert t.unit("vcp").latency_ps == latency_ns * NS


def test_pipelined_vcp_nodes_accept_rays_faster_with_the_same_latency(make_machine):
    slow = dict(vcp__node_latency_ns=300, **FULL)
    a = simulate(make_machine(**slow), fidelity="vector")
    b = simulate(make_machine(vcp__node_pipeline_stages=4, **slow), fidelity="vector")
    assert a.bottleneck == "vcp" and b.bottleneck == "pvm"
    assert b.units["vcp"].latency_ps == a.units["vcp"].latency_ps == 9 * 300 * NS
    assert b.units["vcp"].interval_ps == 75 * NS


def test_a_4ary_tree_shortens_a_rays_latency(make_machine):
    a = simulate(make_machine(**FULL), fidelity="vector")
    b = simulate(make_machine(vcp__arity=4, **FULL), fidelity="vector")
    assert a.latency_ps - b.latency_ps == (9 - 5) * 80 * NS
    assert b.cost["vcp_nodes"] == 128 + 32 + 8 + 2 + 1 and a.cost["vcp_nodes"] == 511


def test_beam_order_reads_every_voxel_once_whatever_the_view(make_machine, scenes_dir):
    cfg = make_machine(volume__n=64, vmu__nodes=4, memory__organisation="skewed",
                  memory__copies=1, rdp__dispatch="beams", memory__cycle_ns=8,
                  rdp__ray_setup_ns=8, lut__latency_ns=8, vcp__node_latency_ns=8,
                  sp__pixel_ns=8)
    frames = []
    for scene in (None, load_scene(scenes_dir / "sphere.yaml")):
        geom = resolve_geometry(cfg, scene, base_dir=scenes_dir)
        s = ray_stream(cfg, geom)
        assert s.dispatched == 64 * 64 and set(s.pvm_cycles.tolist()) == {16}
        t = machine_timing(cfg)
        ev = simulate_event(t, s)
        frames.append(ev.frame_time_ps)
        assert ev.frame_time_ps == (64 * 64 - 1) * 16 * 8 * NS + t.latency_ps
    assert frames[0] == frames[1]
    # Beam order reads one voxel per plane, whatever the interpolation.
    assert machine_timing(make_machine(rdp__dispatch="beams",
                                  vmu__interpolation="continuous")).pvm_cycles_per_ray == 1


@pytest.mark.parametrize("organisation,copies", [("skewed", 1), ("triplicated", 3)])
def test_beams_of_a_smaller_volume_pay_its_extent_in_every_unit(organisation, copies, make_machine,
                                                                scenes_dir):
    """A 64-plane beam machine with 4 nodes on a 32^3 volume: 32 x 32 beams of 32 voxels,
    8 passes each, in the memory, the LUT and the VCP alike (not the machine's 16).
    Worked by hand (8 ns everywhere): intervals 8 x 8 = 64 ns; latency RDP 8 + PVM 64 +
    LUT (7 x 8 + 8) + VCP (7 x 8 + (2 levels + the pass accumulator) x 8) + SP 8 = 224 ns;
    the memory-bound frame (1024 - 1) x 64 + 224 = 65,696 ns.  (Before, the LUT and the
    VCP paid 16 passes: a 128 ns interval, twice the memory's, on the skewed memory.)"""
    cfg = make_machine(volume__n=64, vmu__nodes=4, memory__organisation=organisation,
                  memory__copies=copies, rdp__dispatch="beams", memory__cycle_ns=8,
                  rdp__ray_setup_ns=8, lut__latency_ns=8, vcp__node_latency_ns=8,
                  sp__pixel_ns=8)
    geom = resolve_geometry(cfg, load_scene(scenes_dir / "rtl-sphere.yaml"), base_dir=scenes_dir)
    assert tuple(geom.dims) == (32, 32, 32)
    s = ray_stream(cfg, geom)
    assert s.dispatched == 32 * 32 and s.passes == 8
    t = machine_timing(cfg)
    assert t.passes == 16                      # the machine's own: ceil(64 / 4)
    ev = simulate_event(t, s)
    assert {u: ev.units[u].interval_ps for u in ("pvm", "lut", "vcp")} == \
        {"pvm": 64 * NS, "lut": 64 * NS, "vcp": 64 * NS}
    assert ev.latency_ps == 224 * NS
    assert ev.frame_time_ps == 65_696 * NS
    assert ev.bottleneck == "pvm"
    from dse.api import run_tier
    for tier in ("analytic", "vector", "auto"):
        assert run_tier(tier, t, s).frame_time_ps == ev.frame_time_ps, tier


def test_beams_of_a_volume_of_the_machines_size_keep_its_passes(make_machine, scenes_dir):
    cfg = make_machine(volume__n=32, vmu__nodes=4, rdp__dispatch="beams")
    geom = resolve_geometry(cfg, load_scene(scenes_dir / "rtl-sphere.yaml"), base_dir=scenes_dir)
    s = ray_stream(cfg, geom)
    assert s.passes is None
    from dse.machine.timing import with_passes
    t = machine_timing(cfg)
    assert with_passes(t, t.passes) is t
    # with_passes is machine_timing's own arithmetic: 8 passes of a 64-plane machine are
    # the 32-plane machine's 8 passes, unit for unit.
    t64 = machine_timing(make_machine(volume__n=64, vmu__nodes=4, rdp__dispatch="beams"))
    assert with_passes(t64, 8).units == t.units


def test_a_sweeps_stream_cache_keeps_beam_streams_of_different_node_counts_apart(make_machine,
                                                                                 scenes_dir):
    """Beams' passes depend on the node count, so the sweep's stream cache (keyed by
    stream_key) must not hand a 4-node machine's stream to an 8-node one."""
    from dse.machine.dispatch import stream_key
    a = make_machine(volume__n=64, vmu__nodes=4, rdp__dispatch="beams")
    b = make_machine(volume__n=64, vmu__nodes=8, rdp__dispatch="beams")
    assert stream_key(a) != stream_key(b)
    geom = resolve_geometry(a, load_scene(scenes_dir / "rtl-sphere.yaml"), base_dir=scenes_dir)
    assert (ray_stream(a, geom).passes, ray_stream(b, geom).passes) == (8, 4)
