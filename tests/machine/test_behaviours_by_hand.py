"""The behaviours that make a closed form inexact, against timelines worked out by hand.

Every case is a tiny machine (n = 1: one VMU node, a VCP tree of no levels,
so it passes rays through in no time) and a few rays.  The comments give the
timeline in ns; both the event model and the vector tier must reproduce it.
"""

from __future__ import annotations

import numpy as np
import pytest

from dse.config import load_machine
from dse.errors import InputError
from dse.machine import machine_timing, stream_from_mask
from dse.tiers.event import simulate_event
from dse.tiers.analytic import simulate_analytic
from dse.tiers.vector import simulate_vector

NS = 1000  # ps per ns

#: RDP 10 ns per ray (it tests pixels, at no cost unless a case says so), PVM 100 ns per
#: ray, LUT, VCP and SP take no time.
TINY = {"volume.n": 1, "rdp.ray_setup_ns": 10, "rdp.cull_mode": "pixels",
        "rdp.pixel_test_ns": 0, "memory.cycle_ns": 100, "lut.latency_ns": 0, "sp.pixel_ns": 0}


def _both(over: dict, mask):
    cfg = load_machine(None, list({**TINY, **over}.items()))
    timing = machine_timing(cfg)
    stream = stream_from_mask(np.asarray(mask, dtype=bool))
    ev, vec = simulate_event(timing, stream), simulate_vector(timing, stream)
    assert ev.frame_time_ps == vec.frame_time_ps
    assert ev.frame_ends_ps == vec.frame_ends_ps
    assert ev.units == vec.units
    return ev


def test_refresh_waits_for_the_cycle_in_progress_then_delays_the_next_ray():
    # Refresh requested every 250 ns, 40 ns long.  PVM: ray 0 [10, 110], ray 1 [110, 210],
    # ray 2 [210, 310] (its cycle began before the request at 250, so the refresh waits),
    # refresh [310, 350], ray 3 [350, 450].
    r = _both({"memory.refresh_interval_ns": 250, "memory.refresh_ns": 40}, [1, 1, 1, 1])
    assert r.frame_time_ps == 450 * NS
    assert r.extra["refresh_stall_s"] == pytest.approx(40e-9)
    assert r.units["pvm"].busy_ps == (100 + 100 + 100 + 140) * NS
    assert _both({}, [1, 1, 1, 1]).frame_time_ps == 410 * NS


def test_refresh_while_the_banks_are_idle_costs_only_its_overlap_with_the_next_ray():
    # Tests 50 ns per pixel.  Ray 0 ready at 60, PVM [60, 160].  Refresh at 250 finds the banks
    # idle: [250, 290).  Ray 1 (3 culled pixels first) is ready at 60 + 150 + 60 = 270,
    # waits 20 ns for the refresh, and is read in [290, 390].
    over = {"rdp.pixel_test_ns": 50, "memory.refresh_interval_ns": 250, "memory.refresh_ns": 40}
    r = _both(over, [1, 0, 0, 0, 1])
    assert r.frame_time_ps == 390 * NS
    assert r.extra["refresh_stall_s"] == pytest.approx(20e-9)
    # Ray 1 one pixel later (ready at 320) meets no refresh at all.
    assert _both(over, [1, 0, 0, 0, 0, 1]).frame_time_ps == 420 * NS


def test_refresh_that_cannot_fit_a_cycle_is_refused():
    with pytest.raises(InputError, match="refresh_interval_ns.*refresh_ns \\+ cycle_ns"):
        load_machine(None, [("memory.refresh_ns", 50), ("memory.refresh_interval_ns", 120)])


def test_full_fifo_blocks_the_rdp_until_the_pvm_takes_a_ray():
    # FIFO RDP->PVM of depth 1.  The RDP is ready with rays at 10, 20, 30, ...; the PVM takes
    # ray 0 at 10, ray 1 at 110, ray 2 at 210, ray 3 at 310.  Ray 2 (ready 30) waits for
    # room until 110, ray 3 (ready 120) until 210: 80 + 90 ns blocked.  Frame: 410 ns.
    r = _both({"fifo.rdp_pvm": 1}, [1, 1, 1, 1])
    assert r.frame_time_ps == 410 * NS
    assert r.units["rdp"].blocked_ps == 170 * NS
    assert r.fifo_max_occupancy["rdp->pvm"] == 1
    deep = _both({"fifo.rdp_pvm": 4}, [1, 1, 1, 1])
    assert deep.units["rdp"].blocked_ps == 0 and deep.frame_time_ps == 410 * NS


def test_a_full_pipelined_stage_takes_no_ray_until_one_leaves():
    # LUT: 90 ns latency in 3 stages, so a ray every 30 ns and at most 3 inside.  PVM 10 ns per
    # ray, SP 100 ns per ray, every FIFO after the PVM one ray deep; the RDP is free (no set-up).
    # Working the recurrences by hand (docs/machine-model.md), the SP stores ray j at
    # 200 + 100 j, the LUT's rays wait at its end 50, 120, 190, 210, 210 ns (rays 5 ... 9),
    # and with all 3 places taken the LUT takes ray 8 at 300 instead of 250, which keeps
    # ray 9 in the PVM until 300: the PVM waits 10 + 6 x 20 + 70 = 200 ns in all.
    over = {"memory.cycle_ns": 10, "rdp.ray_setup_ns": 0, "lut.latency_ns": 90,
            "lut.pipeline_stages": 3, "sp.pixel_ns": 100, "fifo.pvm_lut": 1,
            "fifo.lut_vcp": 1, "fifo.vcp_sp": 1}
    r = _both(over, [1] * 10)
    lut = machine_timing(load_machine(None, list({**TINY, **over}.items()))).unit("lut")
    assert lut.capacity == 3
    assert r.frame_time_ps == 1100 * NS
    assert r.units["lut"].blocked_ps == (50 + 120 + 190 + 210 + 210) * NS
    assert r.units["pvm"].blocked_ps == 200 * NS
    assert r.units["rdp"].blocked_ps == 100 * NS


def test_bursty_rdp_makes_the_closed_form_a_lower_bound():
    # Tests 50 ns, set-up 10 ns.  Ray 0 (2 culled pixels first) is ready at 160, ray 1 at 220,
    # ray 2 (4 culled first) at 480; the PVM reads [160, 260], [260, 360], [480, 580].
    over = {"rdp.pixel_test_ns": 50}
    mask = [0, 0, 1, 1, 0, 0, 0, 0, 1]
    r = _both(over, mask)
    assert r.frame_time_ps == 580 * NS
    cfg = load_machine(None, list({**TINY, **over}.items()))
    an = simulate_analytic(machine_timing(cfg), stream_from_mask(np.asarray(mask, bool)))
    assert an.frame_time_ps == 480 * NS < r.frame_time_ps       # RDP busy: 9 x 50 + 3 x 10
    assert an.error_bound_ps is None and an.why.startswith("approximate")


# Volume reloads: n = 1, 3 copies of 1 byte at 10 MB/s = 300 ns per load (100 ns broadcast).
# A fresh frame of two rays: RDP ready at S + 10, S + 20; PVM [S + 10, S + 110],
# [S + 110, S + 210]; the frame ends (and the PVM has read it) at S + 210.
RELOAD = {"host.reload_per_frame": True, "host.link_mb_per_s": 10, "run.frames": 2}


def test_reload_without_overlap_loads_after_the_last_read_then_renders():
    # load 0 [0, 300], frame 0 ends 510; load 1 [510, 810], frame 1 ends 1020.
    r = _both(RELOAD, [1, 1])
    assert r.load_ps == 300 * NS
    assert r.frame_ends_ps == (510 * NS, 1020 * NS)
    assert r.frame_time_ps == 510 * NS and r.run_ps == 1020 * NS


def test_overlapped_reload_loads_the_next_volume_while_this_frame_renders():
    # load 1 [300, 600] runs during frame 0; frame 1 starts at 600 and ends at 810.  Load 2
    # waits for the link (600) and for frame 0's buffer (read by 510): [600, 900], end 1110.
    r = _both({**RELOAD, "host.overlap": True}, [1, 1])
    assert r.frame_ends_ps == (510 * NS, 810 * NS)
    r3 = _both({**RELOAD, "host.overlap": True, "run.frames": 3}, [1, 1])
    assert r3.frame_ends_ps == (510 * NS, 810 * NS, 1110 * NS)
    assert r3.frame_time_ps == 300 * NS


def test_broadcast_sends_one_copy():
    # 100 ns loads: frame 0 ends 310; load 1 [310, 410]; frame 1 ends 620.
    r = _both({**RELOAD, "host.broadcast": True}, [1, 1])
    assert r.frame_ends_ps == (310 * NS, 620 * NS)


# SP filter: SP 100 ns per pixel, filter 150 ns per frame, two frames of two rays back to back.
# Frame 0: PVM [10, 110], [110, 210]; SP stores at 210 and 310; filtered [310, 460].
FILTER = {"sp.pixel_ns": 100, "sp.frame_filter_ns": 150, "run.frames": 2}


def test_filter_with_one_screen_memory_holds_the_next_frame_back():
    # Frame 1's rays reach the SP at 310 and 410 but wait for the filter: stored at 560 and 660,
    # filtered [660, 810].
    r = _both(FILTER, [1, 1])
    assert r.frame_ends_ps == (460 * NS, 810 * NS)
    assert r.frame_time_ps == 350 * NS


def test_double_buffered_filter_overlaps_the_next_frame():
    # Frame 1 is stored at 410 and 510 into the other memory; filtered [510, 660].
    r = _both({**FILTER, "sp.double_buffer": True}, [1, 1])
    assert r.frame_ends_ps == (460 * NS, 660 * NS)
    assert r.frame_time_ps == 200 * NS


def test_one_frame_ends_when_its_filter_does():
    r = _both({"sp.frame_filter_ns": 150}, [1, 1])
    assert r.frame_time_ps == (210 + 150) * NS


def test_new_keys_default_to_the_papers_baseline():
    t = machine_timing(load_machine(None, []))
    assert not t.refresh_on and t.filter_ps == 0 and t.reload_ps == 0 and t.frames == 1
    assert t.load_ps == 0


@pytest.mark.parametrize("over", [
    {"memory.refresh_interval_ns": 700, "memory.refresh_ns": 150, "rdp.pixel_test_ns": 20,
     "lut.latency_ns": 90, "lut.pipeline_stages": 3, "sp.pixel_ns": 120, "fifo.lut_vcp": 1},
    {**FILTER, "sp.double_buffer": True, "run.frames": 3, "fifo.vcp_sp": 1},
    {**RELOAD, "host.overlap": True, "run.frames": 3, "sp.frame_filter_ns": 100},
])
def test_every_behaviour_runs_unchanged_on_simpy_with_identical_results(over):
    simpy = pytest.importorskip("simpy")
    cfg = load_machine(None, list({**TINY, **over}.items()))
    timing = machine_timing(cfg)
    stream = stream_from_mask(np.random.default_rng(3).random(120) < 0.6)
    ours, theirs = simulate_event(timing, stream), simulate_event(timing, stream, kernel=simpy)
    assert ours.frame_ends_ps == theirs.frame_ends_ps
    assert ours.units == theirs.units
    assert ours.fifo_max_occupancy == theirs.fifo_max_occupancy
    assert ours.ray_latency_mean_ps == theirs.ray_latency_mean_ps
