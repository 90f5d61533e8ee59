"""The assembled machine on the event kernel: build, connect, run, collect.

    SCU -> RDP -> [fifo] -> PVM -> [fifo] -> LUT -> [fifo] -> VCP -> [fifo] -> SP

A run covers ``run.frames`` frames of the same ray stream, back to back.
Frame f ends when the SP has stored (and filtered) its last pixel and the
RDP has tested its last pixel; the first frame starts at t = 0, so its end
includes the SCU's volume load.  The reported frame time is the first
frame's end for one frame, and the steady-state period (end of the last frame
minus end of the one before) for more.  This module is the event tier (the
reference for every other tier).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from ..result import TimingResult, UnitStats
from .fifo import Fifo
from .frames import FrameSignals
from .lut import Lut
from .pvm import Pvm
from .raystream import RayStream
from .rdp import Rdp
from .scu import Scu
from .sp import Sp
from .timing import UNIT_ORDER, MachineTiming
from .vcp import Vcp

__all__ = ["simulate_event", "run_event", "collect", "EventRun", "default_kernel",
           "pick_bottleneck", "frame_ends"]


def default_kernel():
    """The project's own event kernel (``dse.sim``)."""
    from .. import sim
    return sim


def pick_bottleneck(busy: dict[str, int]) -> str:
    """The unit busiest over the frame; ties go to the upstream unit (UNIT_ORDER)."""
    best, best_busy = "none", 0
    for name in UNIT_ORDER:
        b = busy.get(name, 0)
        if b > best_busy:
            best, best_busy = name, b
    return best


def frame_ends(stored: list[int], scan_end: list[int], filter_ps: int) -> list[int]:
    """End of each frame without a filter: max(stored_f, scan_end_f, end_{f-1}).

    (With a filter the SP signals each frame's end itself.)
    """
    ends, last = [], 0
    for a, b in zip(stored, scan_end):
        last = max(a, b, last) + filter_ps
        ends.append(last)
    return ends


@dataclass
class EventRun:
    """The units and signals of one finished event run (for collecting and for sampling)."""
    timing: MachineTiming
    stream: RayStream
    rdp: Rdp
    pvm: Pvm
    units: list
    fifos: list
    scu: Scu
    signals: FrameSignals
    events: int | None

    @property
    def ends_ps(self) -> list[int]:
        """End of every frame (ps from t = 0)."""
        t = self.signals.times
        if self.timing.filter_ps:
            return list(t["end"])
        return frame_ends(t["stored"], t["scan_end"], 0)


def run_event(timing: MachineTiming, stream: RayStream, kernel=None,
              frame_streams: tuple[RayStream, ...] | None = None) -> EventRun:
    """Build, connect and run the machine for ``timing.frames`` frames.

    Every frame scans ``stream``, unless ``frame_streams`` gives one stream per
    frame (the sampled tier runs pieces of two frames that way).
    """
    kernel = kernel or default_kernel()
    env = kernel.Environment()
    streams = tuple(frame_streams) if frame_streams is not None else (stream,) * timing.frames
    if len(streams) != timing.frames:
        raise ValueError(f"{len(streams)} frame streams for {timing.frames} frames")
    rays = tuple(s.dispatched for s in streams)
    # build
    signals = FrameSignals(env, timing.frames)
    scu = Scu(env, timing, signals)
    rdp = Rdp(env, timing.unit("rdp"), timing, streams, signals)
    needs_read_done = timing.reload_ps > 0 and timing.frames > 1
    pvm = Pvm(env, timing.unit("pvm"), timing, rays, signals if needs_read_done else None)
    lut = Lut(env, timing.unit("lut"))
    vcp = Vcp(env, timing.unit("vcp"))
    sp = Sp(env, timing.unit("sp"), timing, rays, signals)
    units = [rdp, pvm, lut, vcp, sp]
    # connect
    fifos = [Fifo(kernel, env, f"{a.name}->{b.name}", depth)
             for a, b, depth in zip(units, units[1:], timing.fifo_depths)]
    rdp.connect(None, fifos[0])
    for i, u in enumerate(units[1:-1], start=1):
        u.connect(fifos[i - 1], fifos[i])
    sp.connect(fifos[-1], None)
    # run
    env.process(scu.run())
    for u in units:
        env.process(u.run())
    if timing.filter_ps and timing.double_buffer:
        env.process(sp.filter_run())
    env.run()
    return EventRun(timing=timing, stream=stream, rdp=rdp, pvm=pvm, units=units, fifos=fifos,
                    scu=scu, signals=signals, events=getattr(env, "events_processed", None))


def simulate_event(timing: MachineTiming, stream: RayStream, kernel=None) -> TimingResult:
    """Run the event model and collect its statistics."""
    t_wall = time.perf_counter()
    run = run_event(timing, stream, kernel)
    return collect(run, time.perf_counter() - t_wall)


def collect(run: EventRun, wall_s: float = 0.0) -> TimingResult:
    """The TimingResult of a finished event run."""
    timing, stream = run.timing, run.stream
    rdp, pvm = run.rdp, run.pvm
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
    for u in run.units:
        busy = u.busy_ps
        if u is sp and not timing.double_buffer:
            busy += sp.filter_busy_ps      # one screen memory: the SP itself filters
        stats[u.name] = UnitStats(busy_ps=busy, blocked_ps=u.blocked_ps, rays=u.rays,
                                  interval_ps=u.timing.interval_ps,
                                  latency_ps=u.timing.latency_ps)
    extra = {}
    if pvm.banks is not None:
        extra["refresh_stall_s"] = pvm.banks.stall_ps * 1e-12
    if timing.filter_ps:
        extra["filter_busy_s"] = sp.filter_busy_ps * 1e-12
    return TimingResult(
        fidelity="event", frame_time_ps=frame_ps, rays_total=stream.pixels,
        rays_dispatched=stream.dispatched, latency_ps=first_latency, initiation_interval_ps=ii,
        bottleneck=pick_bottleneck({k: v.busy_ps for k, v in stats.items()}),
        units=stats, load_ps=timing.load_ps,
        ray_latency_mean_ps=(sp.latency_sum_ps / n) if n else 0.0,
        ray_latency_max_ps=sp.latency_max_ps,
        fifo_mean_occupancy={f.name: f.mean_occupancy(run_ps) for f in run.fifos},
        fifo_max_occupancy={f.name: f.max_len for f in run.fifos},
        events=run.events, wall_s=wall_s, frames=K, run_ps=run_ps, frame_ends_ps=tuple(ends),
        error_bound_ps=0.0, why="reference: the discrete-event model", extra=extra)
