"""The RDP's scan order (``rdp.order``) and its scanline segments (docs/machine-model.md).

``scanline``: rows 0 ... H-1, each left to right; a segment is a row.  ``tiles``:
tiles of T x T pixels (the last tile row and column narrower), tile rows top to
bottom, tiles left to right, scanline order inside a tile; a segment is one row of
one tile.  Scan positions count pixels in that order from 0.
"""

from __future__ import annotations

import numpy as np

__all__ = ["scan_positions", "segment_starts", "row_holes"]


def _tile_geometry(y: np.ndarray, x: np.ndarray, w: int, h: int, t: int):
    ty, tx = y // t, x // t
    th = np.minimum(t, h - ty * t)          # height of the tile row
    tw = np.minimum(t, w - tx * t)          # width of the tile column
    start = ty * t * w + tx * t * th        # scan position of the tile's first pixel
    return start + (y - ty * t) * tw


def scan_positions(pixel: np.ndarray, w: int, h: int, order: str = "scanline",
                   tile_px: int = 16) -> np.ndarray:
    """Scan position of each row-major pixel index ``pixel`` (y * w + x)."""
    pixel = np.asarray(pixel, dtype=np.int64)
    if order == "scanline":
        return pixel
    y, x = pixel // w, pixel % w
    return _tile_geometry(y, x, w, h, tile_px) + x % tile_px


def segment_starts(w: int, h: int, order: str = "scanline", tile_px: int = 16) -> np.ndarray:
    """Scan positions where the frame's segments begin, increasing."""
    if order == "scanline":
        return np.arange(h, dtype=np.int64) * w
    cols = np.arange(0, w, tile_px, dtype=np.int64)
    y, x = np.meshgrid(np.arange(h, dtype=np.int64), cols, indexing="ij")
    return np.sort(_tile_geometry(y.ravel(), x.ravel(), w, h, tile_px))


def row_holes(mask: np.ndarray) -> int:
    """Rows of a (h, w) dispatch mask whose dispatched pixels are not one interval (0 in
    exact arithmetic for a convex box; counted to show floating point never breaks it)."""
    m = np.asarray(mask, dtype=bool)
    if m.size == 0:
        return 0
    count = m.sum(axis=1)
    any_ = count > 0
    first = np.argmax(m, axis=1)
    last = m.shape[1] - 1 - np.argmax(m[:, ::-1], axis=1)
    return int(np.count_nonzero(any_ & (last - first + 1 != count)))
