"""The machine's exact timing recurrences, compiled with numba.

For ray g of the run (frames back to back) and unit k (0 RDP, 1 PVM, 2 LUT,
3 VCP, 4 SP) with interval I_k, latency L_k, capacity C_k and output FIFO
depth F_k, the event model (dse/machine/) obeys, with take = s and leave = x
(with several pipelines, g - 1, g - C and g - F count the rays of ray g's own
pipeline, and "RDP free" is its own RDP's; the PVM's reads take the ray's own
memory cycles):

    RDP   x0_g = max(t_g + gap_g * test + setup, s1_{g-F0})   t_g: RDP free again
    unit  s_g  = max(x^{k-1}_g, s_{g-1} + I_k, x_{g-C_k})
          x_g  = max(s_g + L_k, s^{k+1}_{g-F_k})              (PVM: s + refresh-aware reads)
    SP    s4_g = max(x3_g, SP free, screen buffer free)        x4_g = s4_g + I_4

plus the frame-level rules of the SCU (loads) and SP (filter) in
docs/machine-model.md.  Every term refers to an earlier ray or an upstream
unit, so one pass over the rays in order gives every time exactly.  Lags are
kept in ring buffers (powers of two), so memory does not grow with the run.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["run_recurrence", "OUT_FIELDS"]

#: Layout of the integer output vector (after the per-frame blocks).
OUT_FIELDS = ("busy0", "busy1", "busy2", "busy3", "busy4",
              "blocked0", "blocked1", "blocked2", "blocked3", "blocked4",
              "wait0", "wait1", "wait2", "wait3",          # sum of time in each FIFO
              "maxocc0", "maxocc1", "maxocc2", "maxocc3",
              "first_latency", "latency_max", "latency_sum", "first_store", "last_store",
              "rays", "refresh_stall", "filter_busy")
_NFIELDS = len(OUT_FIELDS)


@njit(cache=True, nogil=True)
def _refresh_serve(start, cycles, c, P, R, ph, state):
    """End of ``cycles`` memory cycles asked for at ``start``; state = [next_k, free, stall].

    The same rule as ``dse.machine.refresh.Banks.serve`` (refresh k due at k P - ph).
    """
    if cycles == 0 or c == 0:
        return start
    t = start if start > state[1] else state[1]
    left = cycles
    while True:
        due = state[0] * P - ph
        if due <= t:
            begin = due if due > state[1] else state[1]
            state[1] = begin + R
            state[0] += 1
            if P >= R:
                last = (t + ph) // P
                if last >= state[0] and state[0] * P - ph >= state[1]:
                    state[1] = last * P - ph + R
                    state[0] = last + 1
            if state[1] > t:
                state[2] += state[1] - t
                t = state[1]
            continue
        fit = (due - t + c - 1) // c
        if fit >= left:
            t += left * c
            state[1] = t
            return t
        t += fit * c
        left -= fit
        state[1] = t


@njit(cache=True, nogil=True)
def run_recurrence(gaps, lane, rdp_of, trailing, frames, test, setup, interval, latency,
                   capacity, depth, cycles, slot_ps, refresh_P, refresh_R, refresh_phase,
                   load0, reload, overlap, filter_ps, double_buffer, lanes, rdps,
                   extra, trail_extra, pvm_off):
    """One pass over the run; returns (ints per OUT_FIELDS, frame ends, frame starts).

    Per ray j of a frame: ``gaps[j]`` pixels its RDP ``rdp_of[j]`` tests up to it,
    ``lane[j]`` its pipeline, ``cycles[j]`` its memory slots of ``slot_ps[j]`` each,
    ``extra[j]`` the RDP's span set-ups (ps) before it; ``trailing[r]``: pixels RDP r
    tests after its last ray, ``trail_extra[r]`` its span set-ups after it
    (``dse.machine.lanes.LanePlan``, ``dse.machine.raycost``).  ``pvm_off``: access -
    cycle, when a ray's data is out after its reads end.  Lags inside a pipeline count
    that pipeline's own rays.
    """
    d = gaps.shape[0]
    lag = 1
    for k in range(4):
        if depth[k] > lag:
            lag = depth[k]
    for k in range(5):
        if capacity[k] > lag:
            lag = capacity[k]
    size = 1
    while size < lag + 2:
        size *= 2
    mask = size - 1
    # Ring buffers per pipeline: take (s) and leave (x) times per unit, by the
    # pipeline's own ray count.
    s = np.zeros((lanes, 5, size), dtype=np.int64)
    x = np.zeros((lanes, 5, size), dtype=np.int64)
    out = np.zeros(_NFIELDS, dtype=np.int64)
    ends = np.zeros(frames, dtype=np.int64)
    starts = np.zeros(frames, dtype=np.int64)
    read_done = np.zeros(frames, dtype=np.int64)
    stored = np.zeros(frames, dtype=np.int64)
    occ_ptr = np.zeros((lanes, 4), dtype=np.int64)  # per FIFO: rays already taken downstream
    count = np.zeros(lanes, dtype=np.int64)         # rays each pipeline has had so far
    prev_e1 = np.zeros(lanes, dtype=np.int64)    # when each PVM's banks are free again
    state = np.zeros((lanes, 3), dtype=np.int64)
    for p in range(lanes):
        state[p, 0] = 1
    refresh = refresh_R > 0 and refresh_P > 0
    I2, I3, I4 = interval[2], interval[3], interval[4]
    L2, L3 = latency[2], latency[3]
    C1, C2, C3 = capacity[1], capacity[2], capacity[3]
    F0, F1, F2, F3 = depth[0], depth[1], depth[2], depth[3]
    rdp_free = np.zeros(rdps, dtype=np.int64)   # each RDP has finished everything before this
    sp_free = 0           # the SP may take its next ray (or pass a frame)
    load_end = 0
    g = -1                # global ray index
    prev_x4 = 0
    back = 2 if double_buffer else 1
    for f in range(frames):
        # SCU: this frame's load, once the buffer it writes has been read.
        L = load0 if f == 0 else reload
        if L > 0:
            prior = f - 2 if overlap else f - 1
            ls = load_end
            if prior >= 0 and read_done[prior] > ls:
                ls = read_done[prior]
            load_end = ls + L
        starts[f] = load_end
        for r in range(rdps):
            if starts[f] > rdp_free[r]:
                rdp_free[r] = starts[f]
        if d == 0:
            v = 0
            for r in range(rdps):
                if rdp_free[r] > v:
                    v = rdp_free[r]
            read_done[f] = v
        # SP: the screen buffer of this frame is free once frame f - back is filtered.
        buf = 0
        if filter_ps > 0 and f >= back:
            buf = ends[f - back]
        if buf > sp_free:
            sp_free = buf
        last_read = 0
        for j in range(d):
            g += 1
            p = lane[j]
            rr = rdp_of[j]
            mm = count[p]
            count[p] = mm + 1
            m = mm & mask
            # RDP
            disp = rdp_free[rr] + (gaps[j] - 1) * test + extra[j]
            r = disp + test + setup
            x0 = r
            if mm >= F0:
                v = s[p, 1, (mm - F0) & mask]
                if v > x0:
                    x0 = v
            out[5] += x0 - r
            out[0] += gaps[j] * test + setup + extra[j]
            rdp_free[rr] = x0
            x[p, 0, m] = x0
            # PVM: banks free, fewer than C1 rays inside, refresh-aware reads
            s1 = x0 if x0 > prev_e1[p] else prev_e1[p]
            if mm >= C1:
                v = x[p, 1, (mm - C1) & mask]
                if v > s1:
                    s1 = v
            if refresh:
                e1 = _refresh_serve(s1, cycles[j], slot_ps[j], refresh_P, refresh_R,
                                    refresh_phase, state[p])
            else:
                e1 = s1 + cycles[j] * slot_ps[j]
            o1 = e1 + pvm_off
            if o1 < s1:
                o1 = s1
            x1 = o1
            if mm >= F1:
                v = s[p, 2, (mm - F1) & mask]
                if v > x1:
                    x1 = v
            out[1] += e1 - s1
            out[6] += x1 - o1
            s[p, 1, m] = s1
            x[p, 1, m] = x1
            prev_e1[p] = e1
            if e1 > last_read:
                last_read = e1
            # LUT
            s2 = x1
            if mm >= 1:
                v = s[p, 2, (mm - 1) & mask] + I2
                if v > s2:
                    s2 = v
            if mm >= C2:
                v = x[p, 2, (mm - C2) & mask]
                if v > s2:
                    s2 = v
            x2 = s2 + L2
            if mm >= F2:
                v = s[p, 3, (mm - F2) & mask]
                if v > x2:
                    x2 = v
            out[2] += I2
            out[7] += x2 - (s2 + L2)
            s[p, 2, m] = s2
            x[p, 2, m] = x2
            # VCP
            s3 = x2
            if mm >= 1:
                v = s[p, 3, (mm - 1) & mask] + I3
                if v > s3:
                    s3 = v
            if mm >= C3:
                v = x[p, 3, (mm - C3) & mask]
                if v > s3:
                    s3 = v
            x3 = s3 + L3
            if mm >= F3:
                v = s[p, 4, (mm - F3) & mask]
                if v > x3:
                    x3 = v
            out[3] += I3
            out[8] += x3 - (s3 + L3)
            s[p, 3, m] = s3
            x[p, 3, m] = x3
            # SP: pixels in scan order, each from its pipeline's FIFO
            s4 = x3 if x3 > sp_free else sp_free
            x4 = s4 + I4
            sp_free = x4
            out[4] += I4
            s[p, 4, m] = s4
            prev_x4 = x4
            # statistics
            lat = x4 - disp
            if g == 0:
                out[18] = lat
                out[21] = x4
            if lat > out[19]:
                out[19] = lat
            out[20] += lat
            out[10] += s1 - x0
            out[11] += s2 - x1
            out[12] += s3 - x2
            out[13] += s4 - x3
            # FIFO occupancy just after ray g entered: its pipeline's rays not yet taken.
            for k in range(4):
                xk = x[p, k, m]
                q = occ_ptr[p, k]
                while q <= mm and s[p, k + 1, q & mask] <= xk:
                    q += 1
                occ_ptr[p, k] = q
                occ = mm + 1 - q
                if occ > out[14 + k]:
                    out[14 + k] = occ
        if d > 0:
            read_done[f] = last_read
        # RDPs: the pixels after the frame's last ray
        scan_end = 0
        for r in range(rdps):
            rdp_free[r] += trailing[r] * test + trail_extra[r]
            out[0] += trailing[r] * test + trail_extra[r]
            if rdp_free[r] > scan_end:
                scan_end = rdp_free[r]
        stored[f] = prev_x4 if d > 0 else sp_free
        e = stored[f]
        if scan_end > e:
            e = scan_end
        if f >= 1 and ends[f - 1] > e:
            e = ends[f - 1]
        ends[f] = e + filter_ps
        out[25] += filter_ps
        if filter_ps > 0 and not double_buffer:
            sp_free = ends[f]
    out[22] = prev_x4
    out[23] = g + 1
    stall = 0
    for p in range(lanes):
        stall += state[p, 2]
    out[24] = stall
    return out, ends, starts
