"""The sampled tier: the event model on a stratified sample of the ray stream.

The scan is cut into windows of consecutive pixels.  With D(p) the time all
work of the pixels before p is done (the RDP has tested them and the SP has
stored their rays), the frame is the sum of the windows' increments
y_i = D(end of i) - D(start of i).  The tier

1. runs the event model exactly on the first windows (from t = 0, with the
   volume load);
2. groups the other windows into strata of neighbours and draws two of each
   at random (the last window is always drawn); a drawn window is simulated
   after a warm-up of the rays just before it, with its DRAM refreshes placed
   where the cheap model below places them in the frame;
3. estimates the frame as the sum of every window's increment a_i in a cheap
   model (``proxy``: the bursty RDP and the refreshing PVM in front of an
   uncontended pipeline) plus the stratified estimate of the residuals: the
   event run's increment minus the cheap model's increment on the same piece
   (a difference estimator with paired pieces, so the warm-up's own error
   cancels), with a Student-t interval and a floor on its half-width.

For several frames the steady-state period comes from the same sample, with
the frame boundary (the last rays of a frame, a filter on one screen memory or
a reload after the last read, the first rays of the next) run as a two-frame
event run.  A filter on two screen memories and a reload into a second volume
buffer add cycles that depend on the frame before last; they are combined
like the analytic tier does, outside the interval (docs/tiers.md).  A stream
too short to sample is simulated whole.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction
from dataclasses import dataclass, replace

import numpy as np

from ..machine.assemble import run_event
from ..machine.raycost import for_stream, pvm_slots
from ..machine.raystream import RayStream, piece_of
from ..machine.timing import MachineTiming
from .result import TimingResult, UnitStats, hardware_fields, pick_bottleneck
from .analytic import _stretched_interval, cycle_stats, rdp_work_ps
from .proxy import proxy_d

__all__ = ["SampleDesign", "simulate_sampled", "SampledEstimate", "estimate_frame",
           "CLOSED_FORM_FIELDS"]


#: The result's fields that the sampled tier does not take from its sample but works out
#: from the unit costs and the ray counts (each unit's busy time and so its utilisation,
#: the busiest unit, the interval, the latency of an empty pipeline; with every ray
#: costing the same they are the event model's exactly, otherwise averages).
CLOSED_FORM_FIELDS = ("bottleneck", "frame_bottleneck", "units.busy_s", "utilization",
                      "initiation_interval_s", "latency_s")


@dataclass(frozen=True)
class SampleDesign:
    """How the sampled tier draws its sample."""
    rays_per_window: int = 32        # mean rays per window
    budget_fraction: float = 0.025   # rays simulated in drawn windows, as a fraction of all
    min_strata: int = 8
    per_stratum: int = 2
    warmup_rays: int | None = None   # default: twice the rays the pipeline holds, plus 16
    confidence: float = 0.99
    #: Least half-width, as a fraction of the frame (docs/tiers.md: the largest error an
    #: unfloored interval missed in the 300-point coverage study is 3.4 times smaller).
    floor_fraction: float = 1e-3


@dataclass(frozen=True)
class SampledEstimate:
    """One frame from a fresh start (no load, no filter), relative to the RDP's start."""
    render_ps: float          # estimate of D(end of frame)
    var_ps2: float            # its variance
    df: int                   # degrees of freedom of the variance estimate
    flow_ps: float            # the same frame right behind an identical one (back to back)
    read_offset_ps: float     # D(end) minus the PVM's last read, in the last window's run
    rays_simulated: int
    windows: int
    drawn: int


def _aligned(first_ray: int, timing: MachineTiming) -> int:
    """The ray a warm-up starts at: with one RDP dealing rays to k pipelines in turn,
    a multiple of k, so the pipelines take the piece's rays in the phase they take
    them in the frame (their round-robin pattern is set by the frame's first rays)."""
    if timing.lanes > 1 and timing.rdps == 1:
        return first_ray - first_ray % timing.lanes
    return first_ray


def _pipeline_rays(timing: MachineTiming) -> int:
    """Rays the machine holds at most: FIFOs and unit places, of every pipeline."""
    lane = timing.fifo_depths[0] + sum(timing.fifo_depths[1:]) + sum(
        u.capacity for u in timing.units[1:4])
    return timing.lanes * lane + timing.rdps * timing.units[0].capacity \
        + timing.units[4].capacity


class _Runner:
    """Event runs on pieces of the scan, and D at pixel boundaries inside them."""

    def __init__(self, timing: MachineTiming, q: np.ndarray, kernel, rng,
                 cycles: np.ndarray | None = None, spans: np.ndarray | None = None,
                 pvm_ps: np.ndarray | None = None) -> None:
        self.q = q
        self.cycles = cycles     # per-ray PVM cycles of the frame (None: the machine's)
        self.spans = spans       # the frame's span set-up positions (None: none)
        self.pvm_ps = pvm_ps     # per-ray PVM bursts of a page-mode DRAM (None: none)
        self.span_ps = timing.rdp_span_ps
        self.kernel = kernel
        self.rng = rng
        self.test = timing.rdp_test_ps
        # A piece is one frame with no load and no filter (those act on whole frames).
        self.bare = replace(timing, frames=1, load_ps=0, reload_ps=0, filter_ps=0)
        self.load_ps = timing.load_ps
        self.timing = timing
        self.pixels = 0
        self.rays = 0

    def run(self, pieces: list[tuple[int, int]], points: list[int], *,
            real_start: bool = False, phase: int | None = None) -> tuple[list[int], int]:
        """Scan the pixel ranges ``pieces`` one after the other, as one frame.

        Returns D at each of ``points`` (positions in the joined scan: the pixels
        before the position are done) and when the PVM's last read ended.
        ``real_start``: the run is the start of the frame (t = 0, with the volume
        load and the true refresh phase); otherwise the refreshes have ``phase``
        (``MachineTiming.refresh_phase_ps``), or a random one when None.
        """
        stream = self.piece(pieces)
        pos = stream.positions
        spans = stream.span_starts
        timing = self.bare
        if real_start:
            timing = replace(timing, load_ps=self.load_ps)
        elif timing.refresh_on:
            if phase is None:
                phase = int(self.rng.integers(0, timing.refresh_interval_ps))
            timing = replace(timing, refresh_phase_ps=phase)
        run = run_event(timing, stream, self.kernel)
        self.rays += stream.dispatched
        sent, done = run.rdp.sent_ps, run.units[-1].done_ps
        start = timing.load_ps
        out = []
        for p in points:
            m = int(np.searchsorted(pos, p))          # rays before position p
            last = int(pos[m - 1]) if m else -1
            rdp = (p - 1 - last) * self.test + self.span_ps * self._spans(spans, last, p - 1)
            if m:
                out.append(max(sent[m - 1] + rdp, done[m - 1]))
            else:
                out.append(start + rdp)
        return out, run.last_read_ps

    @staticmethod
    def _spans(spans, a: int, b: int) -> int:
        """Span set-ups at scan positions in (a, b]."""
        if spans is None or b <= a:
            return 0
        return int(np.searchsorted(spans, b, side="right") - np.searchsorted(spans, a, "right"))

    def piece(self, pieces, first_pixel: int = 0):
        """The stream of the frame's pixel ranges ``pieces``, joined."""
        return piece_of(self.q, self.cycles, pieces, first_pixel, self.spans, self.pvm_ps)

    def joint(self, t0: int, hb: int) -> int:
        """Time from the end of one frame's pixels to the end of the next frame's first hb.

        A two-frame event run: the pixels [t0, end) of a frame, then the pixels
        [0, hb) of the next, with what happens between frames (the SP filter on one
        screen memory, a reload that waits for the last read).  A filter on a second
        screen memory, or a reload into a second volume buffer, waits for the frame
        before, which this run does not have; ``_period`` adds those cycles.
        """
        t = self.timing
        joint = replace(t, frames=2, load_ps=0,
                        reload_ps=0 if t.overlap else t.reload_ps,
                        filter_ps=0 if t.double_buffer else t.filter_ps)
        if joint.refresh_on:
            joint = replace(joint, refresh_phase_ps=int(
                self.rng.integers(0, joint.refresh_interval_ps)))
        q, pixels = self.q, self.pixels
        run = run_event(joint, None, self.kernel,
                        frame_streams=(self.piece([(t0, pixels)]), self.piece([(0, hb)])))
        self.rays += int(np.searchsorted(q, pixels) - np.searchsorted(q, t0)
                         + np.searchsorted(q, hb))
        times = run.signals.times
        ends = [max(a, b) for a, b in zip(times["stored"], times["scan_end"])]
        return ends[1] - ends[0]


def estimate_frame(timing: MachineTiming, stream: RayStream, rng: np.random.Generator,
                   kernel=None, design: SampleDesign = SampleDesign()) -> SampledEstimate | None:
    """The sampled estimate of one frame's render (see the module docstring); None when
    the stream is too short to be worth sampling."""
    pixels, d = stream.pixels, stream.dispatched
    q = np.cumsum(stream.gaps) - 1 if d else np.zeros(0, dtype=np.int64)
    cyc = stream.pvm_cycles
    spans = stream.span_starts if timing.rdp_span_ps else None
    pps = stream.pvm_ps
    runner = _Runner(timing, q, kernel, rng, cyc, spans, pps)
    full_cycles, full_slot = pvm_slots(timing, stream)
    runner.pixels = pixels
    warm = design.warmup_rays or 2 * _pipeline_rays(timing) + 16
    per_sample = warm + design.rays_per_window
    n_strata = int(design.budget_fraction * d // (design.per_stratum * per_sample))
    if d == 0 or n_strata < design.min_strata:
        return None                      # too short to be worth sampling
    w_pix = max(1, round(pixels * design.rays_per_window / d))
    bounds = np.unique(np.append(np.arange(0, pixels, w_pix), pixels))
    W = bounds.size - 1
    # The control variate: D at every window boundary in the cheap model (real start time).
    d_proxy = proxy_d(timing, stream.gaps, bounds, timing.load_ps, cycles=full_cycles,
                      slot=full_slot, spans=spans) - timing.load_ps
    proxy = np.diff(d_proxy)
    # Head: windows up to the one holding ray number `warm`, so later warm-ups fit the frame.
    c = int(np.searchsorted(bounds, q[min(warm, d - 1)], side="right"))
    c = min(max(c, 1), W - 1)
    hb = int(bounds[c])
    (head,), _ = runner.run([(0, hb)], [hb], real_start=True)
    head -= timing.load_ps

    def increment(i: int) -> tuple[float, float]:
        """(residual of window i, D(end) - last read) from a run of warm-up and window.

        The residual is the event run's increment minus the cheap model's increment on
        the same piece, so what the short warm-up gets wrong cancels as far as the cheap
        model gets it wrong the same way.
        """
        a, b = int(bounds[i]), int(bounds[i + 1])
        k = int(np.searchsorted(q, a))
        a0 = int(q[_aligned(k - warm, timing)]) if k > warm else 0
        lo, hi = np.searchsorted(q, [a0, b])
        sub = q[lo:hi] - a0
        gaps = np.diff(sub, prepend=-1)
        sub_cyc, sub_slot = full_cycles[lo:hi], full_slot[lo:hi]
        sub_spans = None
        if spans is not None:
            s0, s1 = np.searchsorted(spans, [a0, b])
            sub_spans = spans[s0:s1] - a0
        cut = np.array([a - a0, b - a0])
        phase = 0
        if timing.refresh_on:
            # Put the run's refreshes where the cheap model puts them in the frame: the
            # window starts at d_proxy[i] (+ load) there, and at `here` in the run.
            here = proxy_d(runner.bare, gaps, cut[:1], cycles=sub_cyc, slot=sub_slot,
                           spans=sub_spans)[0]
            phase = int((d_proxy[i] + timing.load_ps - here) % timing.refresh_interval_ps)
        pa, pb = proxy_d(runner.bare, gaps, cut, 0, phase, cycles=sub_cyc, slot=sub_slot,
                         spans=sub_spans)
        (da, db), last = runner.run([(a0, b)], [a - a0, b - a0], phase=phase)
        return (db - da) - (pb - pa), db - last

    last_r, read_offset = increment(W - 1)
    last_y = proxy[W - 1] + last_r
    middle = np.arange(c, W - 1)
    n_strata = min(n_strata, max(1, middle.size // design.per_stratum))
    strata = np.array_split(middle, n_strata)
    total = head + float(proxy[middle].sum()) + last_y
    var, df, drawn = 0.0, 0, 0
    for h in strata:
        if h.size == 0:
            continue
        n_h = min(design.per_stratum, h.size)
        pick = np.sort(rng.choice(h, size=n_h, replace=False))
        resid = np.array([increment(int(i))[0] for i in pick])
        drawn += n_h
        total += h.size * float(resid.mean())
        if n_h >= 2:
            var += h.size ** 2 * (1 - n_h / h.size) * float(resid.var(ddof=1)) / n_h
            df += n_h - 1
    flow = total
    if timing.frames > 1:
        # Frame f + 1's first windows run behind frame f's last rays, across the boundary.
        t0 = int(q[_aligned(max(d - warm, 0), timing)])
        flow = total - head + runner.joint(t0, hb)
    return SampledEstimate(total, var, df, flow, read_offset, runner.rays, W, drawn + 1)


def simulate_sampled(timing: MachineTiming, stream: RayStream, rng: np.random.Generator,
                     kernel=None, design: SampleDesign = SampleDesign()) -> TimingResult:
    """Frame time estimate with a ``design.confidence`` interval from a sample of windows."""
    from scipy.special import stdtrit
    t_wall = time.perf_counter()
    timing = for_stream(timing, stream)
    # Several RDPs each set their own pipeline's rhythm from the frame's start, which a
    # warm-up from empty does not recover (measured: biased by up to 0.6 %, intervals
    # missing the exact frame): simulate every ray instead.
    est = None if timing.rdps > 1 else estimate_frame(timing, stream, rng, kernel, design)
    if est is None:
        from .event import simulate_event
        r = simulate_event(timing, stream, kernel)
        why = ("several RDPs: every ray simulated (a sample's warm-up does not recover "
               "their pipelines' rhythm)" if timing.rdps > 1
               else "the stream is too short to sample: every ray simulated")
        return replace(r, fidelity="sampled", ci_ps=(float(r.frame_time_ps),) * 2,
                       error_bound_ps=None, wall_s=time.perf_counter() - t_wall, why=why)
    half = 0.0
    if est.var_ps2 > 0 and est.df > 0:
        half = float(stdtrit(est.df, 0.5 + design.confidence / 2)) * math.sqrt(est.var_ps2)
    first = timing.load_ps + est.render_ps + timing.filter_ps
    K = timing.frames
    frame = first if K == 1 else _period(timing, est)
    # A few windows where the cheap model errs (a refresh while the bottleneck starves, a
    # FIFO filling) may all escape the draw: never claim less than this.
    half = max(half, design.floor_fraction * frame)
    why = (f"{est.drawn} of {est.windows} windows drawn, {est.rays_simulated:,} of "
           f"{stream.dispatched * K:,} rays simulated; {design.confidence:.0%} interval; "
           f"closed form, not from the sample: {', '.join(CLOSED_FORM_FIELDS)}")
    if K > 1 and ((timing.filter_ps and timing.double_buffer)
                  or (timing.reload_ps and timing.overlap)):
        why += ("; the cycles of a double-buffered filter or an overlapped reload are "
                "combined in closed form, outside the interval")
    d = stream.dispatched
    st = timing
    if stream.pvm_ps is not None:
        st = replace(timing, memory_cycle_ps=1, memory_access_ps=1 + timing.pvm_offset_ps)
    interval, per = _stretched_interval(st, cycle_stats(stream), d)
    busy = {name: per[name] * d for name in per}          # per unit instance
    rdp_total = rdp_work_ps(st, stream.pixels, d)
    busy["rdp"] = Fraction(rdp_total, timing.rdps)
    stats = {u.name: UnitStats(busy_ps=int(round(busy[u.name] * timing.instances(u.name))) * K,
                               rays=d * K, interval_ps=u.interval_ps, latency_ps=u.latency_ps,
                               instances=timing.instances(u.name))
             for u in timing.units}
    frame_ps = int(round(frame))
    ends = tuple(int(round(first + f * frame)) for f in range(K)) if K > 1 else ()
    return TimingResult(
        fidelity="sampled", frame_time_ps=frame_ps, rays_total=stream.pixels,
        rays_dispatched=d, latency_ps=timing.latency_ps,
        initiation_interval_ps=float(interval), bottleneck=pick_bottleneck(busy), units=stats,
        load_ps=timing.load_ps, ci_ps=(float(frame - half), float(frame + half)),
        why=why, wall_s=time.perf_counter() - t_wall, frames=K,
        run_ps=ends[-1] if ends else None, frame_ends_ps=ends,
        extra={"rays_simulated": est.rays_simulated, "windows_drawn": est.drawn,
               "windows": est.windows, "closed_form_fields": list(CLOSED_FORM_FIELDS)},
        **hardware_fields(timing))


def _period(timing: MachineTiming, est: SampledEstimate) -> float:
    """Steady-state period of several frames from the sampled frame (cf. analytic._period)."""
    F, L = timing.filter_ps, timing.reload_ps
    cycles = [est.flow_ps]                 # the joint run holds one-memory filters and reloads
    if timing.double_buffer:
        cycles.append(F)                   # the filter engine, frame after frame
    if L and timing.overlap:
        read = est.render_ps - est.read_offset_ps
        cycles += [L, (L + read) / 2]      # the link; a buffer is loaded, then read
    return max(cycles)
