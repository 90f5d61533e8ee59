"""A folded VMU (vmu.nodes < volume.n) pays per pass in the PVM, the LUT and the VCP.

Every expected number below is worked by hand from docs/machine-model.md ("Folded
nodes"), not computed by the code under test.  p = ceil(n / nodes) passes; with an
unpipelined LUT of 35 ns and VCP nodes of 80 ns:

    PVM  interval = latency = p x cycle
    LUT  interval = p x lut_ii,  latency = (p - 1) x lut_ii + lut_latency
    VCP  interval = p x node_ii, latency = (p - 1) x node_ii + (levels + 1) x node_latency
         (the tree composites every pass; the pass accumulator after the root merges them)

Full screen of 64 x 64 = 4096 pixels, culling off, RDP 50 ns per ray (no pixel test),
SP 50 ns: frame = 4095 x interval of the slowest unit + the sum of the latencies.
"""

from __future__ import annotations

import pytest

from dse.api import simulate
from dse.machine import machine_timing


NS = 1000
BASE = dict(screen__width=64, screen__height=64, rdp__culling=False, rdp__pixel_test_ns=0,
            rdp__ray_setup_ns=50, sp__pixel_ns=50)

CASES = {
    # n = 256 on 32 nodes, 25 ns memory: p = 8.  PVM 8 x 25 = 200; LUT 8 x 35 = 280;
    # VCP: 5 levels, 8 x 80 = 640 per ray, latency 7 x 80 + 6 x 80 = 1040.  The memory
    # alone (200 ns) is not the limit: the VCP is, at 640 ns.
    # Latency 50 + 200 + 280 + 1040 + 50 = 1620; frame 4095 x 640 + 1620 = 2,622,420 ns.
    "issue-example": (dict(volume__n=256, vmu__nodes=32, memory__cycle_ns=25),
                      {"pvm": 200, "lut": 280, "vcp": 640}, {"lut": 280, "vcp": 1040},
                      "vcp", 1620, 2_622_420),
    # n = 64 on 16 nodes, 100 ns memory: p = 4.  PVM 400; LUT 4 x 35 = 140; VCP 4 levels,
    # 4 x 80 = 320, latency 3 x 80 + 5 x 80 = 640.  Latency 50 + 400 + 140 + 640 + 50 = 1280;
    # PVM-bound: 4095 x 400 + 1280 = 1,639,280 ns.
    "pvm-bound": (dict(volume__n=64, vmu__nodes=16, memory__cycle_ns=100),
                  {"pvm": 400, "lut": 140, "vcp": 320}, {"lut": 140, "vcp": 640},
                  "pvm", 1280, 1_639_280),
    # n = 128 on 16 nodes, 25 ns memory, VCP nodes in 4 stages (20 ns): p = 8.  PVM 200;
    # LUT 8 x 35 = 280; VCP 8 x 20 = 160, latency 7 x 20 + (4 + 1) x 80 = 540.
    # Latency 50 + 200 + 280 + 540 + 50 = 1120; LUT-bound: 4095 x 280 + 1120 = 1,147,720 ns.
    "lut-bound": (dict(volume__n=128, vmu__nodes=16, memory__cycle_ns=25,
                       vcp__node_pipeline_stages=4),
                  {"pvm": 200, "lut": 280, "vcp": 160}, {"lut": 280, "vcp": 540},
                  "lut", 1120, 1_147_720),
    # n = 16 on one node, 10 ns memory, a LUT of 35 stages (1 ns per look-up): p = 16.
    # PVM 160; LUT 16 x 1 = 16, latency 15 x 1 + 35 = 50; VCP: no tree, the accumulator
    # alone: 16 x 80 = 1280, latency 15 x 80 + 80 = 1280.  Latency 50 + 160 + 50 + 1280 +
    # 50 = 1590; VCP-bound: 4095 x 1280 + 1590 = 5,243,190 ns.
    "one-node": (dict(volume__n=16, vmu__nodes=1, memory__cycle_ns=10,
                      lut__pipeline_stages=35),
                 {"pvm": 160, "lut": 16, "vcp": 1280}, {"lut": 50, "vcp": 1280},
                 "vcp", 1590, 5_243_190),
}


@pytest.mark.parametrize("name", list(CASES))
def test_unit_costs_of_a_folded_machine(name, make_machine):
    over, interval, latency, _, lat_ns, _ = CASES[name]
    t = machine_timing(make_machine(**BASE, **over))
    for unit, ns in interval.items():
        assert t.unit(unit).interval_ps == ns * NS, unit
    for unit, ns in latency.items():
        assert t.unit(unit).latency_ps == ns * NS, unit
    assert t.latency_ps == lat_ns * NS


@pytest.mark.parametrize("fidelity", ["event", "analytic", "vector", "sampled", "auto"])
@pytest.mark.parametrize("name", list(CASES))
def test_every_tier_pays_the_passes(name, fidelity, make_machine):
    over, _, _, bottleneck, lat_ns, frame_ns = CASES[name]
    r = simulate(make_machine(**BASE, **over), fidelity=fidelity)
    assert r.rays_dispatched == 4096
    assert r.bottleneck == bottleneck
    if fidelity == "sampled":
        lo, hi = r.ci_ps
        assert lo <= frame_ns * NS <= hi
        assert abs(r.frame_time_ps - frame_ns * NS) <= 1e-3 * frame_ns * NS
    else:
        assert r.frame_time_ps == frame_ns * NS
        assert r.latency_ps == lat_ns * NS


def test_the_pass_accumulator_is_a_vcp_node_of_its_own(make_machine):
    # 32 leaves: 16 + 8 + 4 + 2 + 1 = 31 tree nodes, and the accumulator.
    folded = machine_timing(make_machine(volume__n=256, vmu__nodes=32)).cost_dict
    flat = machine_timing(make_machine(volume__n=32)).cost_dict
    assert folded["vcp_nodes"] == 32 and flat["vcp_nodes"] == 31
    assert folded["vcp_levels"] == flat["vcp_levels"] == 5
