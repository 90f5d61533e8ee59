"""The ray stream the RDP produces for one frame, reduced to what timing needs.

Timing never needs voxels, nor even ray directions: only which pixels are
dispatched, in scan order, and (for a memory whose cost varies from ray to
ray, such as the skewed memory) how many memory cycles each ray takes in the
PVM.  A culled pixel costs the RDP its test time and nothing else, so culled
runs are folded into the next dispatched ray's gap.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

__all__ = ["RayStream", "stream_from_mask", "stream_from_positions", "full_stream",
           "piece_of"]


@dataclass(frozen=True)
class RayStream:
    """Pixels tested and rays dispatched in one frame.

    gaps[j]: pixels the RDP tests from just after dispatched ray j-1 up to and
    including ray j (so ``gaps.sum() + trailing == pixels``); trailing: pixels
    tested after the last dispatched ray.  pvm_cycles[j], when given: the memory
    cycles ray j takes in the PVM (otherwise every ray takes the machine's
    ``MachineTiming.pvm_cycles_per_ray``).  first_pixel: the scan position of this
    stream's pixel 0 in its frame (a piece of a frame starts later; it decides which
    RDP tests a pixel when there are several).
    """
    pixels: int
    gaps: np.ndarray
    trailing: int
    pvm_cycles: Optional[np.ndarray] = None
    first_pixel: int = 0
    #: Scan positions (increasing) where the RDP sets up a scanline segment's span
    #: (cull_mode spans); None: no span set-ups.
    span_starts: Optional[np.ndarray] = None
    #: Per ray: its PVM time in ps when the memory's cost depends on the rays and is not
    #: a count of equal cycles (page-mode DRAM); one burst, never split by a refresh.
    pvm_ps: Optional[np.ndarray] = None
    #: Passes every ray makes through the PVM, the LUT and the VCP when the scene, not the
    #: machine, sets them (beams of a volume shorter than the machine's n:
    #: ceil(extent / nodes)); None: the machine's ``MachineTiming.passes``.
    passes: Optional[int] = None
    #: Per ray: the bank reads (voxels read, over every node or module) when the memory's
    #: model counts them ray by ray (the skewed memory, page-mode DRAM: stored voxels in
    #: front of the eye only); None: every ray reads the machine's planes
    #: (``dse.cost.rules.memory_reads``).
    reads: Optional[np.ndarray] = None

    def __post_init__(self) -> None:
        if self.pvm_cycles is not None and self.pvm_cycles.shape[0] != self.gaps.shape[0]:
            raise ValueError(f"{self.pvm_cycles.shape[0]} pvm_cycles for "
                             f"{self.gaps.shape[0]} rays")
        if self.pvm_ps is not None and self.pvm_ps.shape[0] != self.gaps.shape[0]:
            raise ValueError(f"{self.pvm_ps.shape[0]} pvm_ps for {self.gaps.shape[0]} rays")
        if self.reads is not None and self.reads.shape[0] != self.gaps.shape[0]:
            raise ValueError(f"{self.reads.shape[0]} reads for {self.gaps.shape[0]} rays")

    def memory_reads(self) -> Optional[int]:
        """Bank reads of the frame's rays when the stream counts them (``reads``), else
        None."""
        return None if self.reads is None else int(self.reads.sum())

    def span_leads(self) -> tuple[Optional[np.ndarray], int]:
        """(per ray: span set-ups the RDP does after the previous ray and before this one;
        set-ups after the last ray), or (None, 0) without span set-ups."""
        if self.span_starts is None:
            return None, 0
        starts = np.asarray(self.span_starts, dtype=np.int64)
        upto = np.searchsorted(starts, self.positions, side="right")   # starts <= q_j
        leads = np.diff(upto, prepend=0).astype(np.int64)
        done = int(upto[-1]) if upto.size else 0
        return leads, int(starts.size - done)

    @property
    def dispatched(self) -> int:
        """Rays the RDP sends in the frame."""
        return int(self.gaps.shape[0])

    @property
    def positions(self) -> np.ndarray:
        """Scan position of each dispatched ray (0 ... pixels - 1)."""
        return np.cumsum(self.gaps) - 1 if self.dispatched else np.zeros(0, dtype=np.int64)


def stream_from_positions(pos: np.ndarray, pixels: int,
                          pvm_cycles: Optional[np.ndarray] = None,
                          first_pixel: int = 0, span_starts: Optional[np.ndarray] = None,
                          pvm_ps: Optional[np.ndarray] = None,
                          reads: Optional[np.ndarray] = None) -> RayStream:
    """Ray stream of the dispatched scan positions ``pos`` (increasing) out of ``pixels``
    (``pvm_cycles``, ``pvm_ps``, ``reads``: per ray, as in :class:`RayStream`)."""
    pos = np.asarray(pos, dtype=np.int64)
    rd = None if reads is None else np.ascontiguousarray(reads, dtype=np.int64)
    spans = None if span_starts is None else np.ascontiguousarray(span_starts, dtype=np.int64)
    if pos.size == 0:
        return RayStream(pixels=int(pixels), gaps=np.zeros(0, dtype=np.int64),
                         trailing=int(pixels),
                         pvm_cycles=None if pvm_cycles is None else np.zeros(0, np.int64),
                         first_pixel=first_pixel, span_starts=spans,
                         pvm_ps=None if pvm_ps is None else np.zeros(0, np.int64),
                         reads=None if reads is None else np.zeros(0, np.int64))
    gaps = np.diff(pos, prepend=-1).astype(np.int64)
    cyc = None if pvm_cycles is None else np.ascontiguousarray(pvm_cycles, dtype=np.int64)
    pps = None if pvm_ps is None else np.ascontiguousarray(pvm_ps, dtype=np.int64)
    return RayStream(pixels=int(pixels), gaps=gaps, trailing=int(pixels - 1 - pos[-1]),
                     pvm_cycles=cyc, first_pixel=first_pixel, span_starts=spans, pvm_ps=pps,
                     reads=rd)


def stream_from_mask(mask: np.ndarray) -> RayStream:
    """Ray stream of a dispatch mask (any shape; read in row-major scan order)."""
    flat = np.ascontiguousarray(mask).reshape(-1)
    return stream_from_positions(np.flatnonzero(flat), int(flat.size))


def full_stream(pixels: int, pvm_cycles: Optional[np.ndarray] = None,
                passes: Optional[int] = None) -> RayStream:
    """Every pixel dispatched (culling off); ``passes``: see ``RayStream.passes``."""
    return RayStream(pixels=pixels, gaps=np.ones(pixels, dtype=np.int64), trailing=0,
                     pvm_cycles=pvm_cycles, passes=passes)


def piece_of(q: np.ndarray, cycles: Optional[np.ndarray], pieces, first_pixel: int = 0,
             spans: Optional[np.ndarray] = None, pvm_ps: Optional[np.ndarray] = None,
             reads: Optional[np.ndarray] = None) -> RayStream:
    """The pixel ranges ``pieces`` [(a, b), ...] of a frame, joined as one stream.

    ``q``: the frame's dispatched scan positions; ``cycles``: their PVM cycles (or
    None); ``spans``: the frame's span set-up positions (or None); ``pvm_ps``: the rays'
    PVM times (or None); ``reads``: their bank reads (or None).  The joined stream's
    first pixel is the first piece's ``a`` (plus ``first_pixel``).
    """
    parts, cyc, sp, pp, rd, base = [], [], [], [], [], 0
    for a, b in pieces:
        lo, hi = np.searchsorted(q, [a, b])
        parts.append(q[lo:hi] - a + base)
        if cycles is not None:
            cyc.append(cycles[lo:hi])
        if pvm_ps is not None:
            pp.append(pvm_ps[lo:hi])
        if reads is not None:
            rd.append(reads[lo:hi])
        if spans is not None:
            s0, s1 = np.searchsorted(spans, [a, b])
            sp.append(spans[s0:s1] - a + base)
        base += b - a
    empty = np.zeros(0, dtype=np.int64)
    pos = np.concatenate(parts) if parts else empty
    c = (np.concatenate(cyc) if cyc else empty) if cycles is not None else None
    s = (np.concatenate(sp) if sp else empty) if spans is not None else None
    t = (np.concatenate(pp) if pp else empty) if pvm_ps is not None else None
    r = (np.concatenate(rd) if rd else empty) if reads is not None else None
    first = first_pixel + (int(pieces[0][0]) if pieces else 0)
    return stream_from_positions(pos, base, c, first, s, t, r)
