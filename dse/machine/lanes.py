"""Which ray pipeline (lane) and which RDP handles each ray of a frame.

With ``pvm.count`` = k ray pipelines (PVM, LUT and VCP tree, each PVM with
its own copy of the volume) the rays are dealt to the lanes as follows:

* one RDP (``rdp.count: 1``): it scans every pixel and sends its j-th
  dispatched ray of the frame to lane j mod k (round robin, restarted at each
  frame so that the SP knows where every pixel comes from);
* k RDPs (``rdp.count`` = k): the pixels are interleaved, pixel q (counted in
  scan order from ``RayStream.first_pixel``) belongs to RDP q mod k, which
  tests only its own pixels and feeds its own lane.

Either way the SP stores the pixels in scan order, taking each from its
lane's FIFO.  The event model and the vector tier both read this plan, so
they deal the rays identically.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .raystream import RayStream

__all__ = ["LanePlan", "lane_plan"]


@dataclass(frozen=True)
class LanePlan:
    """One frame's rays dealt to lanes and RDPs (arrays over the dispatched rays).

    lane[j]: the pipeline of ray j; rdp[j]: the RDP that sends it; gaps[j]: pixels
    that RDP tests from just after its previous ray up to and including ray j;
    trailing[r]: pixels RDP r tests after its last ray; pixels[r]: pixels RDP r tests.
    """
    lanes: int
    rdps: int
    lane: np.ndarray
    rdp: np.ndarray
    gaps: np.ndarray
    trailing: np.ndarray
    pixels: np.ndarray

    def lane_rays(self, p: int) -> np.ndarray:
        """Indices of the rays of lane p, in order."""
        return np.flatnonzero(self.lane == p)

    def rdp_rays(self, r: int) -> np.ndarray:
        """Indices of the rays RDP r sends, in order."""
        return np.flatnonzero(self.rdp == r)


def lane_plan(stream: RayStream, lanes: int = 1, rdps: int = 1) -> LanePlan:
    """Deal ``stream``'s rays to ``lanes`` pipelines fed by ``rdps`` RDPs (1 or lanes)."""
    if lanes < 1 or rdps not in (1, lanes):
        raise ValueError(f"rdps must be 1 or lanes (got lanes={lanes}, rdps={rdps})")
    d = stream.dispatched
    gaps = np.asarray(stream.gaps, dtype=np.int64)
    if rdps == 1:
        lane = (np.arange(d, dtype=np.int64) % lanes) if lanes > 1 \
            else np.zeros(d, dtype=np.int64)
        return LanePlan(lanes, 1, lane, np.zeros(d, dtype=np.int64), gaps,
                        np.array([stream.trailing], dtype=np.int64),
                        np.array([stream.pixels], dtype=np.int64))
    k = lanes
    fp = int(stream.first_pixel)
    u = np.cumsum(gaps) - 1 + fp                  # absolute pixel of each ray
    lane = u % k
    # First pixel of each RDP in this frame, and how many pixels it tests.
    u0 = fp + (np.arange(k, dtype=np.int64) - fp) % k
    end = fp + stream.pixels
    count = np.maximum(0, -(-(end - u0) // k))
    local = (u - u0[lane]) // k
    out_gaps = np.empty(d, dtype=np.int64)
    trailing = count.copy()
    for p in range(k):
        idx = np.flatnonzero(lane == p)
        if idx.size:
            out_gaps[idx] = np.diff(local[idx], prepend=-1)
            trailing[p] = count[p] - 1 - local[idx[-1]]
    return LanePlan(k, k, lane.astype(np.int64), lane.astype(np.int64), out_gaps, trailing,
                    count.astype(np.int64))
