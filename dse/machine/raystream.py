"""The ray stream the RDP produces for one frame, reduced to what timing needs.

Timing never needs voxels, nor even ray directions: only which pixels are
dispatched, in scan order.  A culled pixel costs the RDP its test time and
nothing else, so culled runs are folded into the next dispatched ray's gap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RayStream", "stream_from_mask", "full_stream"]


@dataclass(frozen=True)
class RayStream:
    """Pixels tested and rays dispatched in one frame.

    gaps[j]: pixels the RDP tests from just after dispatched ray j-1 up to and
    including ray j (so ``gaps.sum() + trailing == pixels``); trailing: pixels
    tested after the last dispatched ray.
    """
    pixels: int
    gaps: np.ndarray
    trailing: int

    @property
    def dispatched(self) -> int:
        return int(self.gaps.shape[0])


def stream_from_mask(mask: np.ndarray) -> RayStream:
    """Ray stream of a dispatch mask (any shape; read in row-major scan order)."""
    flat = np.ascontiguousarray(mask).reshape(-1)
    idx = np.flatnonzero(flat)
    if idx.size == 0:
        return RayStream(pixels=int(flat.size), gaps=np.zeros(0, dtype=np.int64),
                         trailing=int(flat.size))
    gaps = np.diff(idx, prepend=-1).astype(np.int64)
    return RayStream(pixels=int(flat.size), gaps=gaps, trailing=int(flat.size - 1 - idx[-1]))


def full_stream(pixels: int) -> RayStream:
    """Every pixel dispatched (culling off)."""
    return RayStream(pixels=pixels, gaps=np.ones(pixels, dtype=np.int64), trailing=0)
