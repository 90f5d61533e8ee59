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

__all__ = ["skip_grid", "bank_skip_grids", "content_box", "sample_bounds"]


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


def sample_bounds(data: np.ndarray, interpolation: str):
    """(lo, hi): the least and greatest value a sample whose footprint starts at each voxel
    can read (discrete: the voxel; continuous: its 2x2x2 cell, voxels past the volume
    reading 0), or None for the literal formula, whose value is not bounded by its voxels.
    Shared by the skip grid and the content box, which the emulator builds together."""
    if interpolation == "discrete":
        return data, data
    if interpolation == "continuous":
        return _cells(data, np.minimum), _cells(data, np.maximum)
    return None


def _all_null(lo: np.ndarray, hi: np.ndarray, null_v: np.ndarray) -> np.ndarray:
    """Whether every value in [lo, hi] (elementwise) is exactly transparent."""
    cum = np.concatenate([[0], np.cumsum(null_v.astype(np.int64))])
    lo = lo.astype(np.int64)
    hi = hi.astype(np.int64)
    return (cum[hi + 1] - cum[lo]) == (hi - lo + 1)


def skip_grid(data: np.ndarray, interpolation: str, null_v: np.ndarray,
              bounds=None) -> np.ndarray:
    """Planes a ray may leap from a transparent sample, per block of ``data`` ([x, y, z]).
    ``bounds``: ``sample_bounds(data, interpolation)`` when already computed."""
    from scipy.ndimage import distance_transform_cdt
    from .compiled import SKIP_BLOCK

    bounds = sample_bounds(data, interpolation) if bounds is None else bounds
    if bounds is None:
        # The literal formula's value is not bounded by its voxels: never leap.
        g = [-(-d // SKIP_BLOCK) for d in data.shape]
        return np.ones(g, dtype=np.uint8)
    lo = _block_reduce(bounds[0], SKIP_BLOCK, np.min, 0)
    hi = _block_reduce(bounds[1], SKIP_BLOCK, np.max, 0)
    empty = _all_null(lo, hi, null_v)
    if not empty.any():
        return np.ones(empty.shape, dtype=np.uint8)
    dist = distance_transform_cdt(empty, metric="chessboard").astype(np.int64)
    if empty.all():
        dist = np.full(empty.shape, 64, dtype=np.int64)
    leap = np.clip(SKIP_BLOCK * (np.minimum(dist, 63) - 1), 1, 252)
    return leap.astype(np.uint8)


def bank_skip_grids(data: np.ndarray, interpolation: str, null_v: np.ndarray, bounds=None):
    """The skip grid in each VMU bank's layout ([b, c, i] blocks, as ``machine_banks``)."""
    g = skip_grid(data, interpolation, null_v, bounds)
    return (np.ascontiguousarray(g.transpose(1, 2, 0)), np.ascontiguousarray(g.transpose(0, 2, 1)),
            np.ascontiguousarray(g))


def content_box(data: np.ndarray, interpolation: str, null_v: np.ndarray,
                zero_null: bool, bounds=None) -> np.ndarray:
    """The inclusive index bounds [lo_x, lo_y, lo_z, hi_x, hi_y, hi_z] of the voxels a
    sample must read to see anything (float64; lo > hi when there is none).  A ray may
    pass over every plane where its sample cannot touch them.

    Discrete: the voxels whose LUT entry is not exactly transparent.  Bilinear: a blend
    of transparent values can be visible (an opacity band), so it is the voxels of every
    2x2x2 cell whose value range holds a value that is not exactly transparent.  The
    literal formula's value is not bounded by its voxels, and when value 0 is not
    transparent samples outside the volume (which read 0) count too: the box is then
    unbounded (lo_x = -inf), as it is when it would be the whole volume (the rays are
    clipped to that anyway).  ``bounds``: ``sample_bounds(data, interpolation)`` when
    already computed."""
    unbounded = np.array([-np.inf, -np.inf, -np.inf, np.inf, np.inf, np.inf])
    if not zero_null or interpolation not in ("discrete", "continuous"):
        return unbounded
    lo, hi = sample_bounds(data, interpolation) if bounds is None else bounds
    live = ~_all_null(lo, hi, null_v)
    reach = 0 if interpolation == "discrete" else 1       # a cell reaches one voxel on
    box = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    for a in range(3):
        hit = np.flatnonzero(live.any(axis=tuple(b for b in range(3) if b != a)))
        if hit.size == 0:
            return box
        box[a], box[3 + a] = hit[0], min(hit[-1] + reach, data.shape[a] - 1)
    if box[:3].min() == 0 and all(box[3 + a] == data.shape[a] - 1 for a in range(3)):
        # The whole volume: the ray's own clipping to the volume is the same, for less.
        box[0] = -np.inf
    return box
