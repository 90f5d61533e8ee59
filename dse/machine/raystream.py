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

    def __post_init__(self) -> None:
        if self.pvm_cycles is not None and self.pvm_cycles.shape[0] != self.gaps.shape[0]:
            raise ValueError(f"{self.pvm_cycles.shape[0]} pvm_cycles for "
                             f"{self.gaps.shape[0]} rays")

    @property
    def dispatched(self) -> int:
        return int(self.gaps.shape[0])

    @property
    def positions(self) -> np.ndarray:
        """Scan position of each dispatched ray (0 ... pixels - 1)."""
        return np.cumsum(self.gaps) - 1 if self.dispatched else np.zeros(0, dtype=np.int64)


def stream_from_positions(pos: np.ndarray, pixels: int,
                          pvm_cycles: Optional[np.ndarray] = None,
                          first_pixel: int = 0) -> RayStream:
    """Ray stream of the dispatched scan positions ``pos`` (increasing) out of ``pixels``."""
    pos = np.asarray(pos, dtype=np.int64)
    if pos.size == 0:
        return RayStream(pixels=int(pixels), gaps=np.zeros(0, dtype=np.int64),
                         trailing=int(pixels),
                         pvm_cycles=None if pvm_cycles is None else np.zeros(0, np.int64),
                         first_pixel=first_pixel)
    gaps = np.diff(pos, prepend=-1).astype(np.int64)
    cyc = None if pvm_cycles is None else np.ascontiguousarray(pvm_cycles, dtype=np.int64)
    return RayStream(pixels=int(pixels), gaps=gaps, trailing=int(pixels - 1 - pos[-1]),
                     pvm_cycles=cyc, first_pixel=first_pixel)


def stream_from_mask(mask: np.ndarray) -> RayStream:
    """Ray stream of a dispatch mask (any shape; read in row-major scan order)."""
    flat = np.ascontiguousarray(mask).reshape(-1)
    return stream_from_positions(np.flatnonzero(flat), int(flat.size))


def full_stream(pixels: int, pvm_cycles: Optional[np.ndarray] = None) -> RayStream:
    """Every pixel dispatched (culling off)."""
    return RayStream(pixels=pixels, gaps=np.ones(pixels, dtype=np.int64), trailing=0,
                     pvm_cycles=pvm_cycles)


def piece_of(q: np.ndarray, cycles: Optional[np.ndarray], pieces, first_pixel: int = 0
             ) -> RayStream:
    """The pixel ranges ``pieces`` [(a, b), ...] of a frame, joined as one stream.

    ``q``: the frame's dispatched scan positions; ``cycles``: their PVM cycles (or
    None).  The joined stream's first pixel is the first piece's ``a`` (plus
    ``first_pixel``).
    """
    parts, cyc, base = [], [], 0
    for a, b in pieces:
        lo, hi = np.searchsorted(q, [a, b])
        parts.append(q[lo:hi] - a + base)
        if cycles is not None:
            cyc.append(cycles[lo:hi])
        base += b - a
    pos = np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)
    c = (np.concatenate(cyc) if cyc else np.zeros(0, dtype=np.int64)) if cycles is not None \
        else None
    first = first_pixel + (int(pieces[0][0]) if pieces else 0)
    return stream_from_positions(pos, base, c, first)
