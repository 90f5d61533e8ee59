"""The closed-form tier: frame = load + (rays - 1) * interval + latency (+ filter).

interval = the slowest unit's time per ray; latency = one ray's time through
the empty pipeline (the sum of the units' latencies).  Exact when every ray
costs the same in every unit and nothing else interferes (``analytic_exact``;
docs/tiers.md): then it equals the event tier to the picosecond.  Outside
that domain it is an approximation: DRAM refresh stretches the PVM's
interval by interval / (interval - refresh); the RDP's tests of culled pixels
give a lower bound; the steady-state period of several frames is the largest
of the cycles a frame must go round (pipeline, filter, host link).

Two more cases (docs/tiers.md): when the PVM's memory cycles vary from ray to
ray (the skewed memory's bank conflicts), the frame lies between the bound
from the cheapest ray and the PVM's total work, and the bound with every ray
at its dearest: the tier reports the lower bound and the gap as its error
bound.  With several pipelines (``pvm.count``) each unit instance serves its
share of the rays; the result is a lower bound, without an error bound.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np

from ..machine.raycost import for_stream
from ..machine.raystream import RayStream
from ..machine.timing import MachineTiming, with_pvm_cycles
from .result import TimingResult, UnitStats, hardware_fields, pick_bottleneck

__all__ = ["simulate_analytic", "analytic_frame_ps", "analytic_exact", "CycleStats",
           "cycle_stats", "rdp_work_ps"]


@dataclass(frozen=True)
class CycleStats:
    """The PVM memory cycles of a frame's rays: least, most and their sum."""
    least: int
    most: int
    total: int

    @property
    def varies(self) -> bool:
        """True when some rays cost more memory cycles than others."""
        return self.least != self.most


def cycle_stats(stream: RayStream | None) -> CycleStats | None:
    """CycleStats of a stream's per-ray PVM cycles, or of its per-ray PVM times in ps
    (page-mode DRAM); None when it carries neither."""
    if stream is None or stream.dispatched == 0:
        return None
    c = stream.pvm_ps if stream.pvm_ps is not None else stream.pvm_cycles
    if c is None:
        return None
    return CycleStats(int(c.min()), int(c.max()), int(np.sum(c, dtype=np.int64)))


def analytic_exact(timing: MachineTiming, pixels: int, dispatched: int,
                   cycles: CycleStats | None = None) -> tuple[bool, str]:
    """(exact?, why): whether the closed form equals the event model for these counts.

    ``cycles``: the per-ray PVM cycles of the stream, when it carries them.
    """
    reasons = []
    if timing.refresh_on:
        reasons.append("DRAM refresh makes the PVM's time per ray vary")
    if timing.rdp_test_ps and dispatched < pixels:
        reasons.append("the RDP's time per ray depends on the culled pixels before it "
                       "(rdp.pixel_test_ns > 0 with culled pixels)")
    if timing.rdp_span_ps and timing.span_segments:
        reasons.append("the RDP's span set-ups come between rays (rdp.cull_mode: spans, "
                       "rdp.span_setup_ns > 0)")
    for u in timing.units:
        if u.latency_ps > u.interval_ps and u.capacity * u.interval_ps < u.latency_ps:
            reasons.append(f"{u.name} holds fewer rays than its latency needs")
    if timing.frames > 1 and (timing.reload_ps or timing.filter_ps):
        reasons.append("frames interact through volume reloads or the SP filter")
    if timing.per_ray_pvm and cycles is None:
        reasons.append("the skewed memory's bank conflicts are not known from the ray "
                       "counts (every ray taken as conflict-free: a lower bound)")
    if cycles is not None and cycles.varies:
        reasons.append(f"the PVM's memory cycles vary from ray to ray ({cycles.least} ... "
                       f"{cycles.most}: bank conflicts or DRAM row misses)")
    if timing.lanes > 1 or timing.rdps > 1:
        reasons.append(f"the rays are dealt among {timing.lanes} pipelines "
                       f"({timing.rdps} RDP{'s' if timing.rdps > 1 else ''})")
    if reasons:
        return False, "; ".join(reasons)
    return True, "every ray costs the same in every unit"


def rdp_work_ps(timing: MachineTiming, pixels: int, dispatched: int) -> int:
    """All the RDPs' work in a frame: pixel tests of the culled pixels, each ray's test
    and set-up, and the span set-ups."""
    # With several RDPs each sets up every segment for its own pixels of it.
    return ((pixels - dispatched) * timing.rdp_test_ps
            + dispatched * timing.unit("rdp").interval_ps
            + timing.rdps * timing.span_segments * timing.rdp_span_ps)


def _stretched_interval(timing: MachineTiming, cycles: CycleStats | None = None,
                        dispatched: int = 0):
    """Slowest per-ray interval of one unit instance, with the PVM's stretched by
    refresh (and its mean over the rays when their cycles vary), divided among the
    instances of a unit; per-unit intervals."""
    # Integers (and exact fractions with refresh): 10^9 rays x 10^9 ps must not round.
    per = {u.name: u.interval_ps for u in timing.units}
    if cycles is not None and dispatched:
        per["pvm"] = Fraction(cycles.total * timing.memory_cycle_ps, dispatched)
    if timing.refresh_on:
        P, R = timing.refresh_interval_ps, timing.refresh_ps
        per["pvm"] = Fraction(per["pvm"] * P, P - R)   # the banks serve rays (P - R) of every P
    for name in per:
        k = timing.instances(name)
        if k > 1:
            per[name] = Fraction(per[name], k)
    return max(per.values()), per


def _render(timing: MachineTiming, pixels: int, d: int, cycles: CycleStats | None):
    """(render, rdp_frame, interval, busy): the first frame's scan-to-last-pixel time."""
    interval, per = _stretched_interval(timing, cycles, d)
    latency = timing.latency_ps
    busy = {name: per[name] * d for name in per}
    # Each RDP tests its share of the pixels (exactly when there is one).
    R = timing.rdps
    rdp_frame = rdp_work_ps(timing, pixels, d)
    if R > 1:
        rdp_frame = Fraction(rdp_frame, R)
    busy["rdp"] = rdp_frame
    if not d:
        return max(0, rdp_frame), rdp_frame, interval, busy
    # One unit instance serves every k-th ray: ceil(d / k) of them.
    terms = []
    for u in timing.units:
        k = timing.instances(u.name)
        stretched = per[u.name] * k
        if u.name == "pvm" and cycles is not None:
            stretched = u.interval_ps     # the cheapest rays: cycles.least (see below)
            if timing.refresh_on:
                P, Rr = timing.refresh_interval_ps, timing.refresh_ps
                stretched = Fraction(stretched * P, P - Rr)
        terms.append((-(-d // k) - 1) * stretched)
    render = max(terms) + latency
    if cycles is not None:
        # The PVM's own work, back to back, between the first ray's set-up and the
        # last ray's way through the LUT, VCP and SP.
        work = Fraction(cycles.total * timing.memory_cycle_ps, timing.lanes)
        if timing.refresh_on:
            P, Rr = timing.refresh_interval_ps, timing.refresh_ps
            work = work * Fraction(P, P - Rr)
        after = sum(u.latency_ps for u in timing.units[2:]) + timing.pvm_offset_ps
        render = max(render, timing.unit("rdp").latency_ps + work + after)
    return max(render, rdp_frame), rdp_frame, interval, busy


def analytic_frame_ps(timing: MachineTiming, pixels: int, dispatched: int,
                      cycles: CycleStats | None = None) -> tuple[int, int, str]:
    """(frame_ps, interval_ps, bottleneck) from counts alone (no ray stream needed).

    ``cycles``: the per-ray PVM cycles' statistics when the rays' costs vary
    (``timing`` then has the cheapest ray's cost, see :func:`simulate_analytic`).
    """
    d = dispatched
    render, rdp_frame, interval, busy = _render(timing, pixels, d, cycles)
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
    """Closed-form frame timing from the ray counts (a stream, or the two counts).

    A stream carrying per-ray PVM cycles (the skewed memory) gives the frame's
    bounds from their least, greatest and total (see the module docstring).
    """
    t_wall = time.perf_counter()
    timing = for_stream(timing, stream)
    cycles = cycle_stats(stream)
    if stream is not None and stream.pvm_ps is not None:
        # Page-mode DRAM: per-ray times in ps; count them as cycles of 1 ps.
        timing = replace(timing, memory_cycle_ps=1,
                         memory_access_ps=1 + timing.pvm_offset_ps)
    if stream is not None:
        pixels, dispatched = stream.pixels, stream.dispatched
    if pixels is None or dispatched is None:
        raise TypeError("simulate_analytic needs a stream or both pixels and dispatched")
    exact, why = analytic_exact(timing, pixels, dispatched, cycles)
    bound = 0.0 if exact else None
    if cycles is not None and not cycles.varies:
        timing, cycles = with_pvm_cycles(timing, cycles.least), None
    if cycles is not None:
        lo_t = with_pvm_cycles(timing, cycles.least)
        frame, interval, bottleneck = analytic_frame_ps(lo_t, pixels, dispatched, cycles)
        # Every ray at its dearest bounds the frame from above when nothing else varies.
        only_cycles, _ = analytic_exact(replace(with_pvm_cycles(timing, cycles.most),
                                                per_ray_pvm=False), pixels, dispatched)
        if only_cycles:
            hi, _, _ = analytic_frame_ps(with_pvm_cycles(timing, cycles.most), pixels,
                                         dispatched)
            bound = float(max(hi - frame, 0))
            why += ("; the frame is the lower bound (cheapest rays, or the PVM's total work "
                    "back to back), the error bound reaches every ray at its dearest")
    else:
        frame, interval, bottleneck = analytic_frame_ps(timing, pixels, dispatched)
        if timing.lanes > 1 and not exact:
            why += "; each unit instance serves its share of the rays: a lower bound"
    culled = pixels - dispatched
    K = timing.frames
    stats = {}
    for u in timing.units:
        per_ray = u.interval_ps
        busy = per_ray * dispatched
        if u.name == "pvm" and cycles is not None:
            busy = cycles.total * timing.memory_cycle_ps
        if u.name == "rdp":
            busy += culled * timing.rdp_test_ps \
                + timing.rdps * timing.span_segments * timing.rdp_span_ps
        stats[u.name] = UnitStats(busy_ps=busy * K, rays=dispatched * K,
                                  interval_ps=u.interval_ps, latency_ps=u.latency_ps,
                                  instances=timing.instances(u.name))
    extra = {}
    run_ps = None
    ends: tuple[int, ...] = ()
    if K > 1:
        one = replace(timing, frames=1)
        if cycles is not None:
            one = with_pvm_cycles(one, cycles.least)
        first, _, _ = analytic_frame_ps(one, pixels, dispatched, cycles)
        ends = tuple(first + f * frame for f in range(K))
        run_ps = ends[-1]
    return TimingResult(
        fidelity="analytic", frame_time_ps=frame, rays_total=pixels, rays_dispatched=dispatched,
        latency_ps=timing.latency_ps, initiation_interval_ps=float(interval),
        bottleneck=bottleneck, units=stats, load_ps=timing.load_ps,
        error_bound_ps=bound,
        why=("exact: " if exact else "approximate: ") + why,
        wall_s=time.perf_counter() - t_wall, frames=K, run_ps=run_ps, frame_ends_ps=ends,
        extra=extra, **hardware_fields(timing))
