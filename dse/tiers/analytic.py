"""The closed-form tier: frame = (rays - 1) * interval + latency.

interval = the slowest unit's time per ray; latency = one ray's time through
the empty pipeline (the sum of the units' latencies).  Exact when every ray
costs the same in every unit and nothing else interferes (see
docs/tiers.md): then it equals the event tier to rounding.  It adds the SCU's
volume load, and the RDP's tests of culled pixels as a lower bound.
"""

from __future__ import annotations

import time

from ..machine.assemble import pick_bottleneck
from ..machine.raystream import RayStream
from ..machine.timing import MachineTiming
from ..result import TimingResult, UnitStats

__all__ = ["simulate_analytic", "analytic_frame_ps"]


def analytic_frame_ps(timing: MachineTiming, pixels: int, dispatched: int) -> tuple[int, int, str]:
    """(frame_ps, interval_ps, bottleneck) from counts alone (no ray stream needed)."""
    units = timing.units
    interval = max(u.interval_ps for u in units)
    latency = timing.latency_ps
    busy = {u.name: u.interval_ps * dispatched for u in units}
    culled = pixels - dispatched
    busy["rdp"] += culled * timing.rdp_test_ps
    if dispatched:
        frame = (dispatched - 1) * interval + latency
    else:
        frame = 0
    frame = max(frame, busy["rdp"])
    return timing.load_ps + frame, interval, pick_bottleneck(busy)


def simulate_analytic(timing: MachineTiming, stream: RayStream | None = None, *,
                      pixels: int | None = None, dispatched: int | None = None) -> TimingResult:
    """Closed-form frame timing from the ray counts (a stream, or the two counts)."""
    t_wall = time.perf_counter()
    if stream is not None:
        pixels, dispatched = stream.pixels, stream.dispatched
    assert pixels is not None and dispatched is not None
    frame, interval, bottleneck = analytic_frame_ps(timing, pixels, dispatched)
    culled = pixels - dispatched
    stats = {}
    for u in timing.units:
        busy = u.interval_ps * dispatched + (culled * timing.rdp_test_ps if u.name == "rdp" else 0)
        stats[u.name] = UnitStats(busy_ps=busy, rays=dispatched, interval_ps=u.interval_ps,
                                  latency_ps=u.latency_ps)
    return TimingResult(
        fidelity="analytic", frame_time_ps=frame, rays_total=pixels, rays_dispatched=dispatched,
        latency_ps=timing.latency_ps, initiation_interval_ps=float(interval),
        bottleneck=bottleneck, units=stats, load_ps=timing.load_ps,
        wall_s=time.perf_counter() - t_wall)
