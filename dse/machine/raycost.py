"""What each ray of a stream costs the RDP and the PVM on a given machine, in ps.

The event model, the vector tier and the sampled tier's cheap model read the same
arrays, so they charge every ray alike:

* RDP, on top of its pixel tests and ray set-up: the span set-ups it does before the
  ray (``cull_mode: spans``; ``RayStream.span_starts``), and those after the last ray;
* PVM: ``cycles[j]`` memory slots of ``slot_ps[j]`` each: the machine's cycles per
  ray (or the skewed memory's per-ray count, ``RayStream.pvm_cycles``) of
  ``memory.cycle_ns``; with page-mode DRAM (``RayStream.pvm_ps``) one slot holding
  the ray's whole burst of reads (a refresh waits for the burst, never splits it).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .raystream import RayStream
from .timing import MachineTiming, with_passes

__all__ = ["rdp_extra", "rdp_extra_by_rdp", "pvm_slots", "for_stream"]


def rdp_extra(timing: MachineTiming, stream: RayStream) -> tuple[np.ndarray, int]:
    """(per ray: RDP ps spent on span set-ups just before it; ps of those after the last)."""
    d = stream.dispatched
    leads, trail = stream.span_leads()
    if leads is None or not timing.rdp_span_ps:
        return np.zeros(d, dtype=np.int64), 0
    return leads * timing.rdp_span_ps, trail * timing.rdp_span_ps


def rdp_extra_by_rdp(timing: MachineTiming, stream: RayStream,
                     rdp_of: np.ndarray | None = None, rdps: int = 1
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(per ray: span set-up ps just before it; per RDP: span set-up ps after its last
    ray).  With several RDPs (pixels interleaved, ``rdp_of[j]`` the RDP of ray j) each
    sets up every segment for its own pixels of it."""
    d = stream.dispatched
    extra = np.zeros(d, dtype=np.int64)
    trail = np.zeros(rdps, dtype=np.int64)
    if stream.span_starts is None or not timing.rdp_span_ps:
        return extra, trail
    if rdps == 1 or rdp_of is None:
        e, t = rdp_extra(timing, stream)
        trail[0] = t
        return e, trail
    starts = np.asarray(stream.span_starts, dtype=np.int64)
    pos = stream.positions
    for r in range(rdps):
        idx = np.flatnonzero(rdp_of == r)
        upto = np.searchsorted(starts, pos[idx], side="right")
        extra[idx] = np.diff(upto, prepend=0) * timing.rdp_span_ps
        trail[r] = (starts.size - (int(upto[-1]) if upto.size else 0)) * timing.rdp_span_ps
    return extra, trail


def pvm_slots(timing: MachineTiming, stream: RayStream) -> tuple[np.ndarray, np.ndarray]:
    """(cycles[j], slot_ps[j]): ray j occupies the banks for cycles[j] slots of slot_ps[j]."""
    d = stream.dispatched
    if stream.pvm_ps is not None:
        return np.ones(d, dtype=np.int64), np.ascontiguousarray(stream.pvm_ps, dtype=np.int64)
    if stream.pvm_cycles is not None:
        cycles = np.ascontiguousarray(stream.pvm_cycles, dtype=np.int64)
    else:
        cycles = np.full(d, timing.pvm_cycles_per_ray, dtype=np.int64)
    return cycles, np.full(d, timing.memory_cycle_ps, dtype=np.int64)


def for_stream(timing: MachineTiming, stream: RayStream | None) -> MachineTiming:
    """``timing`` with the span set-ups the stream really has (a stream built by hand
    has none) and the passes its rays make (``RayStream.passes``: beams of a volume
    smaller than the machine).  Every tier starts from it, so all charge a ray alike; a
    timing already adapted to ``stream`` (or ``stream`` None) comes back as it is, the
    same object.  (Page-mode DRAM's per-ray times, ``RayStream.pvm_ps``, are one slot
    each: ``pvm_slots``.)"""
    if stream is None:
        return timing
    segs = 0 if (stream.span_starts is None or not timing.rdp_span_ps) \
        else int(stream.span_starts.shape[0])
    if segs != timing.span_segments:
        timing = replace(timing, span_segments=segs)
    if stream.passes is not None:
        timing = with_passes(timing, stream.passes)
    return timing

