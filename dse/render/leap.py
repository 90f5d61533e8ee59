"""Exact empty-space leaping for the emulator's float64 path.

A sample that reads an exactly transparent LUT entry (alpha' = 1 and K = 0) is an
identity of compositing, so leaving it out changes nothing.  This module finds, per
block of SKIP_BLOCK^3 voxels, how many planes a ray may advance from a transparent
sample in that block knowing that every sample it passes is transparent too:

* a block is *empty* when every sample whose footprint starts in it is transparent
  (discrete: every voxel value in it; continuous: every integer between the smallest
  and largest value of the 2x2x2 cells starting in it, so any rounded bilinear value
  is covered; voxels past the volume count as 0);
* with d the chessboard distance (in blocks) to the nearest non-empty block, every
  voxel within SKIP_BLOCK (d - 1) of any voxel of the block lies in an empty block;
* along a ray the principal-axis index moves by exactly 1 per plane and each in-plane
  index by at most 1 (|step| <= 1 on the principal axis), so with one voxel kept as a
  margin for floating-point rounding the ray may advance SKIP_BLOCK (d - 1) planes.
"""

from __future__ import annotations

import numpy as np

__all__ = ["skip_grid", "bank_skip_grids"]


def _block_reduce(a: np.ndarray, block: int, fn, fill) -> np.ndarray:
    g = [-(-d // block) for d in a.shape]
    pad = np.full([x * block for x in g], fill, dtype=a.dtype)
    pad[:a.shape[0], :a.shape[1], :a.shape[2]] = a
    return fn(pad.reshape(g[0], block, g[1], block, g[2], block), axis=(1, 3, 5))


def _cells(data: np.ndarray, fn) -> np.ndarray:
    """fn (min/max) over each 2x2x2 cell starting at a voxel (voxels past the end read 0)."""
    pad = np.zeros(tuple(d + 1 for d in data.shape), dtype=data.dtype)
    pad[:-1, :-1, :-1] = data
    m = fn(pad[:-1], pad[1:])
    m = fn(m[:, :-1], m[:, 1:])
    return fn(m[:, :, :-1], m[:, :, 1:])


def skip_grid(data: np.ndarray, interpolation: str, null_v: np.ndarray) -> np.ndarray:
    """Planes a ray may leap from a transparent sample, per block of ``data`` ([x, y, z])."""
    from scipy.ndimage import distance_transform_cdt
    from .kernels import SKIP_BLOCK

    if interpolation == "discrete":
        lo = _block_reduce(data, SKIP_BLOCK, np.min, 0).astype(np.int64)
        hi = _block_reduce(data, SKIP_BLOCK, np.max, 0).astype(np.int64)
    elif interpolation == "continuous":
        lo = _block_reduce(_cells(data, np.minimum), SKIP_BLOCK, np.min, 0).astype(np.int64)
        hi = _block_reduce(_cells(data, np.maximum), SKIP_BLOCK, np.max, 0).astype(np.int64)
    else:
        # The literal formula's value is not bounded by its voxels: never leap.
        g = [-(-d // SKIP_BLOCK) for d in data.shape]
        return np.ones(g, dtype=np.uint8)
    cum = np.concatenate([[0], np.cumsum(null_v.astype(np.int64))])
    empty = (cum[hi + 1] - cum[lo]) == (hi - lo + 1)
    if not empty.any():
        return np.ones(empty.shape, dtype=np.uint8)
    dist = distance_transform_cdt(empty, metric="chessboard").astype(np.int64)
    if empty.all():
        dist = np.full(empty.shape, 64, dtype=np.int64)
    leap = np.clip(SKIP_BLOCK * (np.minimum(dist, 63) - 1), 1, 252)
    return leap.astype(np.uint8)


def bank_skip_grids(data: np.ndarray, interpolation: str, null_v: np.ndarray):
    """The skip grid in each VMU bank's layout ([b, c, i] blocks, as ``machine_banks``)."""
    g = skip_grid(data, interpolation, null_v)
    return (np.ascontiguousarray(g.transpose(1, 2, 0)), np.ascontiguousarray(g.transpose(0, 2, 1)),
            np.ascontiguousarray(g))
