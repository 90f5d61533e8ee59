"""The event tier: the discrete-event model run on every ray, the reference for the others.

:func:`dse.machine.assemble.run_event` builds the machine's units on the event kernel and
runs the frame; :func:`collect` reads the units' counters into a :class:`TimingResult`.
"""

from __future__ import annotations

import time

from ..machine.assemble import EventRun, run_event
from ..machine.raystream import RayStream
from ..machine.timing import UNIT_ORDER, MachineTiming
from .result import TimingResult, UnitStats, hardware_fields, per_instance_busy, pick_bottleneck

__all__ = ["simulate_event", "collect"]


def simulate_event(timing: MachineTiming, stream: RayStream, kernel=None) -> TimingResult:
    """The event model's result for ``stream`` on the machine ``timing``, on ``kernel``
    (default :mod:`dse.sim`)."""
    t_wall = time.perf_counter()
    run = run_event(timing, stream, kernel)
    return collect(run, time.perf_counter() - t_wall)


def collect(run: EventRun, wall_s: float = 0.0) -> TimingResult:
    """The TimingResult of a finished event run."""
    timing, stream = run.timing, run.stream
    rdp = run.rdp
    sp = run.units[-1]
    ends = run.ends_ps
    K = timing.frames
    frame_ps = ends[0] if K == 1 else ends[-1] - ends[-2]
    run_ps = ends[-1]
    n = len(sp.done_ps)
    if n >= 2:
        ii = (sp.done_ps[-1] - sp.done_ps[0]) / (n - 1)
    else:
        ii = float(max(u.interval_ps for u in timing.units))
    first_latency = (sp.done_ps[0] - rdp.dispatch_ps[0]) if n else timing.latency_ps
    stats = {}
    for name in UNIT_ORDER:
        group = run.all_units[name]
        busy = sum(u.busy_ps for u in group)
        if name == "sp" and not timing.double_buffer:
            busy += sp.filter_busy_ps      # one screen memory: the SP itself filters
        t = timing.unit(name)
        stats[name] = UnitStats(busy_ps=busy, blocked_ps=sum(u.blocked_ps for u in group),
                                rays=sum(u.rays for u in group), interval_ps=t.interval_ps,
                                latency_ps=t.latency_ps, instances=len(group))
    extra = {}
    if run.pvm.banks is not None:
        extra["refresh_stall_s"] = sum(p.banks.stall_ps for p in run.all_units["pvm"]) * 1e-12
    if timing.filter_ps:
        extra["filter_busy_s"] = sp.filter_busy_ps * 1e-12
    fifos = run.all_fifos
    return TimingResult(
        fidelity="event", frame_time_ps=frame_ps, rays_total=stream.pixels,
        rays_dispatched=stream.dispatched, latency_ps=first_latency, initiation_interval_ps=ii,
        bottleneck=pick_bottleneck(per_instance_busy(stats)),
        units=stats, load_ps=timing.load_ps,
        ray_latency_mean_ps=(sp.latency_sum_ps / n) if n else 0.0,
        ray_latency_max_ps=sp.latency_max_ps,
        # Several pipelines: rays waiting in all of a FIFO's copies; the fullest copy.
        fifo_mean_occupancy={nm: sum(f.mean_occupancy(run_ps) for f in fs)
                             for nm, fs in fifos.items()},
        fifo_max_occupancy={nm: max(f.max_len for f in fs) for nm, fs in fifos.items()},
        events=run.events, wall_s=wall_s, frames=K, run_ps=run_ps, frame_ends_ps=tuple(ends),
        error_bound_ps=0.0, why="reference: the discrete-event model", extra=extra,
        **hardware_fields(timing))
