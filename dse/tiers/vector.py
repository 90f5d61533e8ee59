"""The vector tier: the event model's exact timing recurrences over the real ray stream.

Every service time in the model is deterministic, so the frame is a max-plus
recurrence over the rays (dse/tiers/recurrence.py): one compiled pass gives
the same integer-picosecond times as the event model, FIFOs and blocking,
DRAM refresh, the bursty RDP, the SP filter and volume reloads included.
Several pipelines, per-ray memory cycles (the skewed memory) and several
RDPs are in the same pass (``dse.machine.lanes`` deals the rays as the event
model does).  Statistics match the event model's, except that a FIFO's maximum occupancy
counts a ray taken at the instant another enters as gone (the event model's
count there depends on which of the two simultaneous events runs first).
"""

from __future__ import annotations

import time

import numpy as np

from ..machine.raystream import RayStream
from ..machine.timing import UNIT_ORDER, MachineTiming
from ..machine.lanes import lane_plan
from ..machine.raycost import pvm_slots, rdp_extra_by_rdp, for_stream
from .result import (PS, TimingResult, UnitStats, hardware_fields, per_instance_busy,
                     pick_bottleneck)
from .recurrence import OUT_FIELDS, run_recurrence

__all__ = ["simulate_vector", "recurrence_args"]

_FIFO_NAMES = tuple(f"{a}->{b}" for a, b in zip(UNIT_ORDER, UNIT_ORDER[1:]))


def recurrence_args(timing: MachineTiming, stream: RayStream) -> tuple:
    """The arguments of ``run_recurrence`` for this machine and stream."""
    u = timing.units
    plan = lane_plan(stream, timing.lanes, timing.rdps)
    cycles, slot = pvm_slots(timing, stream)
    extra, trail_extra = rdp_extra_by_rdp(timing, stream, plan.rdp, timing.rdps)
    return (np.ascontiguousarray(plan.gaps, dtype=np.int64),
            np.ascontiguousarray(plan.lane, dtype=np.int64),
            np.ascontiguousarray(plan.rdp, dtype=np.int64),
            np.ascontiguousarray(plan.trailing, dtype=np.int64), timing.frames,
            timing.rdp_test_ps, timing.rdp_setup_ps,
            np.array([x.interval_ps for x in u], dtype=np.int64),
            np.array([x.latency_ps for x in u], dtype=np.int64),
            np.array([x.capacity for x in u], dtype=np.int64),
            np.array(timing.fifo_depths, dtype=np.int64),
            cycles, slot,
            timing.refresh_interval_ps if timing.refresh_on else 0,
            timing.refresh_ps if timing.refresh_on else 0, timing.refresh_phase_ps,
            timing.load_ps, timing.reload_ps, timing.overlap,
            timing.filter_ps, timing.double_buffer, timing.lanes, timing.rdps,
            extra, trail_extra, timing.pvm_offset_ps)


def simulate_vector(timing: MachineTiming, stream: RayStream) -> TimingResult:
    """Frame timing by the exact recurrences (same answer as ``simulate_event``)."""
    t_wall = time.perf_counter()
    timing = for_stream(timing, stream)
    ints, ends, _starts = run_recurrence(*recurrence_args(timing, stream))
    o = dict(zip(OUT_FIELDS, (int(v) for v in ints)))
    ends = [int(e) for e in ends]
    K = timing.frames
    frame_ps = ends[0] if K == 1 else ends[-1] - ends[-2]
    run_ps = ends[-1]
    n = o["rays"]
    ii = ((o["last_store"] - o["first_store"]) / (n - 1) if n >= 2
          else float(max(x.interval_ps for x in timing.units)))
    stats = {}
    for k, unit in enumerate(timing.units):
        busy = o[f"busy{k}"]
        if unit.name == "sp" and not timing.double_buffer:
            busy += o["filter_busy"]      # one screen memory: the SP itself filters
        stats[unit.name] = UnitStats(busy_ps=busy, blocked_ps=o[f"blocked{k}"],
                                     rays=n, interval_ps=unit.interval_ps,
                                     latency_ps=unit.latency_ps,
                                     instances=timing.instances(unit.name))
    extra = {}
    if timing.refresh_on:
        extra["refresh_stall_s"] = o["refresh_stall"] * PS
    if timing.filter_ps:
        extra["filter_busy_s"] = o["filter_busy"] * PS
    return TimingResult(
        fidelity="vector", frame_time_ps=frame_ps, rays_total=stream.pixels,
        rays_dispatched=stream.dispatched,
        latency_ps=o["first_latency"] if n else timing.latency_ps,
        initiation_interval_ps=ii,
        bottleneck=pick_bottleneck(per_instance_busy(stats)),
        units=stats, load_ps=timing.load_ps,
        ray_latency_mean_ps=(o["latency_sum"] / n) if n else 0.0,
        ray_latency_max_ps=o["latency_max"],
        fifo_mean_occupancy={name: (o[f"wait{k}"] / run_ps if run_ps > 0 else 0.0)
                             for k, name in enumerate(_FIFO_NAMES)},
        fifo_max_occupancy={name: o[f"maxocc{k}"] for k, name in enumerate(_FIFO_NAMES)},
        error_bound_ps=0.0, why="exact: every service time is deterministic",
        wall_s=time.perf_counter() - t_wall, frames=K, run_ps=run_ps,
        frame_ends_ps=tuple(ends), extra=extra, **hardware_fields(timing))
