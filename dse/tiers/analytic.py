"""The closed-form tier: frame = load + (rays - 1) * interval + latency (+ filter).

interval = the slowest unit's time per ray; latency = one ray's time through
the empty pipeline (the sum of the units' latencies).  Exact when every ray
costs the same in every unit and nothing else interferes (``analytic_exact``;
docs/tiers.md): then it equals the event tier to the picosecond.  Outside
that domain it is an approximation: DRAM refresh stretches the PVM's
interval by interval / (interval - refresh); the RDP's tests of culled pixels
give a lower bound; the steady-state period of several frames is the largest
of the cycles a frame must go round (pipeline, filter, host link).
"""

from __future__ import annotations

import time
from fractions import Fraction

from ..machine.assemble import pick_bottleneck
from ..machine.raystream import RayStream
from ..machine.timing import MachineTiming
from ..result import TimingResult, UnitStats

__all__ = ["simulate_analytic", "analytic_frame_ps", "analytic_exact"]


def analytic_exact(timing: MachineTiming, pixels: int, dispatched: int) -> tuple[bool, str]:
    """(exact?, why): whether the closed form equals the event model for these counts."""
    reasons = []
    if timing.refresh_on:
        reasons.append("DRAM refresh makes the PVM's time per ray vary")
    if timing.rdp_test_ps and dispatched < pixels:
        reasons.append("the RDP's time per ray depends on the culled pixels before it "
                       "(rdp.pixel_test_ns > 0 with culled pixels)")
    for u in timing.units:
        if u.latency_ps > u.interval_ps and u.capacity * u.interval_ps < u.latency_ps:
            reasons.append(f"{u.name} holds fewer rays than its latency needs")
    if timing.frames > 1 and (timing.reload_ps or timing.filter_ps):
        reasons.append("frames interact through volume reloads or the SP filter")
    if reasons:
        return False, "; ".join(reasons)
    return True, "every ray costs the same in every unit"


def _stretched_interval(timing: MachineTiming) -> tuple[int, dict[str, float]]:
    """Slowest interval, with the PVM's stretched by refresh; per-unit intervals."""
    # Integers (and exact fractions with refresh): 10^9 rays x 10^9 ps must not round.
    per = {u.name: u.interval_ps for u in timing.units}
    if timing.refresh_on:
        P, R = timing.refresh_interval_ps, timing.refresh_ps
        per["pvm"] = Fraction(per["pvm"] * P, P - R)   # the banks serve rays (P - R) of every P
    return max(per.values()), per


def analytic_frame_ps(timing: MachineTiming, pixels: int, dispatched: int) -> tuple[int, int, str]:
    """(frame_ps, interval_ps, bottleneck) from counts alone (no ray stream needed)."""
    interval, per = _stretched_interval(timing)
    latency = timing.latency_ps
    d = dispatched
    busy = {name: per[name] * d for name in per}
    rdp_frame = (pixels - d) * timing.rdp_test_ps + d * timing.unit("rdp").interval_ps
    busy["rdp"] = rdp_frame
    render = (d - 1) * interval + latency if d else 0
    render = max(render, rdp_frame)
    first = timing.load_ps + render + timing.filter_ps
    frame = first
    if timing.frames > 1:
        frame = _period(timing, d, interval, rdp_frame, render)
    return int(round(frame)), int(round(interval)), pick_bottleneck(busy)


def _period(timing: MachineTiming, d: int, interval: float, rdp_frame: int,
            render: float) -> float:
    """Steady-state frame period: the longest cycle a frame goes round."""
    F, L = timing.filter_ps, timing.reload_ps
    flow = max(d * interval, rdp_frame)          # frames back to back through the pipeline
    cycles = [flow + (F if not timing.double_buffer else 0)]
    if timing.double_buffer:
        cycles.append(F)
    if L:
        # The PVM has read a frame's last ray one downstream latency before it ends.
        after_pvm = sum(u.latency_ps for u in timing.units[2:])
        read = max(render - after_pvm, 0)
        if timing.overlap:
            cycles += [L, Fraction(L + read, 2)]   # link; two buffers per load + read
        else:
            cycles.append(L + read)                # load, then render up to the last read
    return max(cycles)


def simulate_analytic(timing: MachineTiming, stream: RayStream | None = None, *,
                      pixels: int | None = None, dispatched: int | None = None) -> TimingResult:
    """Closed-form frame timing from the ray counts (a stream, or the two counts)."""
    t_wall = time.perf_counter()
    if stream is not None:
        pixels, dispatched = stream.pixels, stream.dispatched
    if pixels is None or dispatched is None:
        raise TypeError("simulate_analytic needs a stream or both pixels and dispatched")
    frame, interval, bottleneck = analytic_frame_ps(timing, pixels, dispatched)
    exact, why = analytic_exact(timing, pixels, dispatched)
    culled = pixels - dispatched
    K = timing.frames
    stats = {}
    for u in timing.units:
        busy = u.interval_ps * dispatched + (culled * timing.rdp_test_ps if u.name == "rdp" else 0)
        stats[u.name] = UnitStats(busy_ps=busy * K, rays=dispatched * K,
                                  interval_ps=u.interval_ps, latency_ps=u.latency_ps)
    extra = {}
    run_ps = None
    ends: tuple[int, ...] = ()
    if K > 1:
        first, _, _ = analytic_frame_ps(_one_frame(timing), pixels, dispatched)
        ends = tuple(first + f * frame for f in range(K))
        run_ps = ends[-1]
    return TimingResult(
        fidelity="analytic", frame_time_ps=frame, rays_total=pixels, rays_dispatched=dispatched,
        latency_ps=timing.latency_ps, initiation_interval_ps=float(interval),
        bottleneck=bottleneck, units=stats, load_ps=timing.load_ps,
        error_bound_ps=0.0 if exact else None,
        why=("exact: " if exact else "approximate: ") + why,
        wall_s=time.perf_counter() - t_wall, frames=K, run_ps=run_ps, frame_ends_ps=ends,
        extra=extra)


def _one_frame(timing: MachineTiming) -> MachineTiming:
    from dataclasses import replace
    return replace(timing, frames=1)
