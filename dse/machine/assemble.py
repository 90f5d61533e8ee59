"""The assembled machine on the event kernel: build, connect, run, collect.

    SCU -> RDP -> [fifo] -> PVM -> [fifo] -> LUT -> [fifo] -> VCP -> [fifo] -> SP

The frame starts at t = 0 (or when the SCU has loaded the volume) and ends
when every unit is done: the SP has stored the last pixel and the RDP has
tested the last pixel.  This module is the event tier (the reference).
"""

from __future__ import annotations

import time

from ..result import TimingResult, UnitStats
from .fifo import Fifo
from .lut import Lut
from .pvm import Pvm
from .raystream import RayStream
from .rdp import Rdp
from .scu import Scu
from .sp import Sp
from .timing import UNIT_ORDER, MachineTiming
from .vcp import Vcp

__all__ = ["simulate_event", "default_kernel", "pick_bottleneck"]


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


def simulate_event(timing: MachineTiming, stream: RayStream, kernel=None) -> TimingResult:
    """Run one frame through the event model and collect its statistics."""
    kernel = kernel or default_kernel()
    t_wall = time.perf_counter()
    env = kernel.Environment()
    # build
    scu = Scu(env, timing.load_ps)
    rdp = Rdp(env, timing.unit("rdp"), timing, stream, scu.start)
    pvm = Pvm(env, timing.unit("pvm"))
    lut = Lut(env, timing.unit("lut"))
    vcp = Vcp(env, timing.unit("vcp"))
    sp = Sp(env, timing.unit("sp"))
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
    env.run()
    frame_ps = max(rdp.done_ps, sp.last_out_ps, timing.load_ps)
    # collect
    d = stream.dispatched
    if d >= 2:
        ii = (sp.done_ps[-1] - sp.done_ps[0]) / (d - 1)
    else:
        ii = float(max(u.interval_ps for u in timing.units))
    busy = {u.name: u.busy_ps for u in units}
    first_latency = (sp.done_ps[0] - rdp.dispatch_ps[0]) if d else timing.latency_ps
    stats = {u.name: UnitStats(busy_ps=u.busy_ps, blocked_ps=u.blocked_ps, rays=u.rays,
                               interval_ps=u.timing.interval_ps, latency_ps=u.timing.latency_ps)
             for u in units}
    horizon = frame_ps
    events = getattr(env, "events_processed", None)
    return TimingResult(
        fidelity="event", frame_time_ps=frame_ps, rays_total=stream.pixels, rays_dispatched=d,
        latency_ps=first_latency, initiation_interval_ps=ii, bottleneck=pick_bottleneck(busy),
        units=stats, load_ps=timing.load_ps,
        ray_latency_mean_ps=(sp.latency_sum_ps / d) if d else 0.0,
        ray_latency_max_ps=sp.latency_max_ps,
        fifo_mean_occupancy={f.name: f.mean_occupancy(horizon) for f in fifos},
        fifo_max_occupancy={f.name: f.max_len for f in fifos},
        events=events, wall_s=time.perf_counter() - t_wall)
