"""A cheap approximate model of the frame, the sampled tier's control variate.

The pipeline with little contention: the bursty RDP, blocked by the room in
front of each unit up to the bottleneck; the PVM with its DRAM refreshes (the
same rule as the event model) holding one ray; the LUT, VCP and SP taking a
ray as soon as they have one and have served the last (their interval and
latency, but no FIFO limits or capacity between them).  It gets the bursts
and the refreshes right and misses what blocking after the PVM and full
pipelined stages add; the event model on a sample of windows measures that.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..machine.timing import MachineTiming
from .recurrence import _refresh_serve

__all__ = ["proxy_d"]


@njit(cache=True, nogil=True)
def _spans_between(spans, a, b):
    """Span set-ups at scan positions in (a, b]."""
    if spans.shape[0] == 0 or b <= a:
        return 0
    return np.searchsorted(spans, b, side="right") - np.searchsorted(spans, a, side="right")


@njit(cache=True, nogil=True)
def _proxy(gaps, bounds, t_start, test, setup, room, bneck, interval, latency, cycles,
           slot, refresh_P, refresh_R, phase, lanes, extra, spans, span_ps, pvm_off):
    """D (the pixels before p tested, their rays stored) at each sorted boundary p."""
    d = gaps.shape[0]
    lag = 1
    for k in range(5):
        if room[k] > lag:
            lag = room[k]
    size = 1
    while size < lag + 1:
        size *= 2
    mask = size - 1
    take = np.zeros((5, size), dtype=np.int64)
    last = np.zeros(5, dtype=np.int64)
    state = np.zeros(3, dtype=np.int64)
    state[0] = 1
    out = np.empty(bounds.shape[0], dtype=np.int64)
    nb = 0
    free1 = 0
    t = t_start
    pix = -1                 # pixel of the last ray
    leave_last = t_start
    done_last = 0
    for j in range(d):
        q = pix + gaps[j]
        # Boundaries up to this ray's pixel see the rays before it.
        while nb < bounds.shape[0] and bounds[nb] <= q:
            p = bounds[nb]
            if j == 0:
                out[nb] = t_start + p * test + span_ps * _spans_between(spans, -1, p - 1)
            else:
                v = leave_last + (p - 1 - pix) * test \
                    + span_ps * _spans_between(spans, pix, p - 1)
                out[nb] = v if v > done_last else done_last
            nb += 1
        r = t + gaps[j] * test + setup + extra[j]
        for k in range(1, bneck + 1):
            if j >= room[k]:
                v = take[k, (j - room[k]) & mask]
                if v > r:
                    r = v
        t = r
        s = r if r > free1 else free1
        take[1, j & mask] = s
        if refresh_R > 0:
            x = _refresh_serve(s, cycles[j], slot[j], refresh_P, refresh_R, phase, state)
        else:
            x = s + cycles[j] * slot[j] // lanes
        free1 = x
        x = x + pvm_off
        if x < s:
            x = s
        for k in range(2, 5):
            s = x
            if j > 0 and last[k] + interval[k] > s:
                s = last[k] + interval[k]
            last[k] = s
            take[k, j & mask] = s
            x = s + latency[k]
        leave_last = r
        done_last = x if x > done_last else done_last
        pix = q
    while nb < bounds.shape[0]:
        p = bounds[nb]
        if d == 0:
            out[nb] = t_start + p * test + span_ps * _spans_between(spans, -1, p - 1)
        else:
            v = leave_last + (p - 1 - pix) * test + span_ps * _spans_between(spans, pix, p - 1)
            out[nb] = v if v > done_last else done_last
        nb += 1
    return out


def proxy_d(timing: MachineTiming, gaps: np.ndarray, bounds, t_start: int = 0,
            phase: int = 0, cycles: np.ndarray | None = None,
            slot: np.ndarray | None = None, spans: np.ndarray | None = None) -> np.ndarray:
    """D in ps at each of the sorted pixel boundaries ``bounds`` of one frame.

    The RDP starts at ``t_start``; refresh k is due at k * interval - ``phase``;
    ``cycles``/``slot``: each ray's PVM slots and their length (default: the machine's
    cycles of one memory cycle; dse.machine.raycost); ``spans``: the scan positions of
    the RDP's span set-ups (None: none).  Several pipelines or RDPs are folded into one
    of each, k times as fast (and without refresh): a cheap stand-in that the sample
    corrects.
    """
    lanes, rdps = timing.lanes, timing.rdps
    d = np.shape(gaps)[0]
    interval = np.array([u.interval_ps // timing.instances(u.name) for u in timing.units],
                        dtype=np.int64)
    latency = np.array([u.latency_ps for u in timing.units], dtype=np.int64)
    if cycles is None:
        cycles = np.full(d, timing.pvm_cycles_per_ray, dtype=np.int64)
    if slot is None:
        slot = np.full(d, timing.memory_cycle_ps, dtype=np.int64)
    spans = np.zeros(0, dtype=np.int64) if (spans is None or not timing.rdp_span_ps) \
        else np.ascontiguousarray(spans, dtype=np.int64)
    pos = np.cumsum(gaps) - 1 if d else np.zeros(0, dtype=np.int64)
    upto = np.searchsorted(spans, pos, side="right")
    extra = (np.diff(upto, prepend=0) * timing.rdp_span_ps).astype(np.int64)
    if d:
        interval[1] = int(np.sum(cycles * slot, dtype=np.int64)) // (d * lanes)
    per = interval.astype(float)
    if timing.refresh_on:
        P, R = timing.refresh_interval_ps, timing.refresh_ps
        per[1] *= P / (P - R)
    b = max(range(1, 5), key=lambda k: (per[k], -k))
    # Rays that fit between the RDP and unit k: the FIFOs and places in between.
    room = np.zeros(5, dtype=np.int64)
    for k in range(1, b + 1):
        # Every pipeline has its own FIFOs and places (the SP's FIFO side too).
        room[k] = max(1, lanes * (sum(timing.fifo_depths[:k]) + sum(
            u.capacity for u in timing.units[1:k])))
    on = timing.refresh_on and lanes == 1
    return _proxy(np.ascontiguousarray(gaps, dtype=np.int64),
                  np.ascontiguousarray(bounds, dtype=np.int64), t_start,
                  timing.rdp_test_ps // rdps, timing.rdp_setup_ps // rdps, room, b, interval,
                  latency, np.ascontiguousarray(cycles, dtype=np.int64),
                  np.ascontiguousarray(slot, dtype=np.int64),
                  timing.refresh_interval_ps if on else 0,
                  timing.refresh_ps if on else 0, phase, lanes, extra, spans,
                  timing.rdp_span_ps, timing.pvm_offset_ps)
