"""The RDP's ray set-up: which pixels are dispatched, and what each ray is told.

This is the one implementation of ray set-up; the timing model counts its
rays and the renderer samples along them.

For a ray o + t d the principal axis a is the axis of the largest |d_a|.  Ties
(exact diagonals) go to the lowest axis index: x before y before z.  The two
other axes, in increasing index order, are the in-plane axes (b, c).  The ray
is sampled once on each plane a = i, i = 0 ... n-1; on plane i its in-plane
position is ``entry + i * step`` with

    entry = (o_b + t_0 d_b, o_c + t_0 d_c),  t_0 = (0 - o_a) / d_a
    step  = (d_b / d_a, d_c / d_a)

and consecutive samples are ``delta_d = |d| / |d_a|`` apart (1 ... sqrt(3)).
When d_a > 0 the planes are visited near to far as i = 0 ... n-1; when
d_a < 0 plane n-1 is the nearest (far to near in node order, as the paper's
VMU nodes emit them).  The parameter of plane i is t_i = (i - o_a) / d_a;
only samples with t_i > 0 are in front of the eye.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camera import Camera

__all__ = ["RaySetup", "principal_axis", "dispatch_mask", "screen_mask", "count_dispatched",
           "setup_rays", "camera_args", "screen_rect", "IN_PLANE_AXES"]

#: In-plane axes (b, c) for each principal axis a.
IN_PLANE_AXES = ((1, 2), (0, 2), (0, 1))


def principal_axis(dirs: np.ndarray) -> np.ndarray:
    """Index of the largest |component| of each direction; ties go to the lower axis."""
    return np.argmax(np.abs(dirs), axis=-1).astype(np.int8)


def camera_args(camera: Camera) -> tuple:
    """The camera as the compiled set-up loops take it: (eye, f, r, u, tan_half_fov, parallel,
    parallel_scale)."""
    return (camera.eye, camera.f, camera.r, camera.u, camera.tan_half_fov, camera.parallel,
            camera.parallel_scale)


#: Below this many pixels a set-up runs in one thread (threads cost more than they save).
THREADED_MIN_PIXELS = 1 << 17


def _threaded(rows: slice | None, pixels: int) -> bool:
    """Threaded loops for a whole large screen; serial for bands (their caller runs
    bands in parallel) and for small screens."""
    return rows is None and pixels >= THREADED_MIN_PIXELS


def screen_rect(camera: Camera, width: int, height: int, dims, margin: int = 2) -> np.ndarray:
    """Inclusive pixel bounds [c_lo, c_hi, q_lo, q_hi] outside which no ray meets the box
    [0, n-1]^3: the bounding rectangle of the box corners' projections, widened by
    ``margin`` pixels (far beyond any rounding of the box test), clipped to the screen
    (c_lo > c_hi when the box is off screen).  The whole screen when a corner lies on or
    behind the eye's plane (perspective), where the projection is not bounded.
    """
    full = np.array([0, width - 1, 0, height - 1], dtype=np.int64)
    hi = np.asarray(dims, dtype=np.float64) - 1.0
    corners = np.array([[x, y, z] for x in (0.0, hi[0]) for y in (0.0, hi[1])
                        for z in (0.0, hi[2])])
    v = corners - camera.eye
    if camera.parallel:
        sx = v @ camera.r / camera.parallel_scale
        sy = v @ camera.u / camera.parallel_scale
    else:
        z = v @ camera.f
        if np.any(z <= 1e-6 * np.linalg.norm(v, axis=1) + 1e-9):
            return full
        sx = (v @ camera.r) / (z * camera.tan_half_fov)
        sy = (v @ camera.u) / (z * camera.tan_half_fov)
    if not (np.all(np.isfinite(sx)) and np.all(np.isfinite(sy))):
        return full
    # Inverse of pixel_ray's sx = (2 (c + 0.5) / w - 1) w / h, sy = 1 - 2 (q + 0.5) / h.
    c = (sx * height / width + 1.0) * width / 2.0 - 0.5
    q = (1.0 - sy) * height / 2.0 - 0.5
    lim = 4.0 * (width + height)             # far off screen either way: clip before int
    rect = np.array([np.floor(np.clip(c.min(), -lim, lim)) - margin,
                     np.ceil(np.clip(c.max(), -lim, lim)) + margin,
                     np.floor(np.clip(q.min(), -lim, lim)) - margin,
                     np.ceil(np.clip(q.max(), -lim, lim)) + margin]).astype(np.int64)
    rect[0], rect[2] = max(rect[0], 0), max(rect[2], 0)
    rect[1], rect[3] = min(rect[1], width - 1), min(rect[3], height - 1)
    return rect


def dispatch_mask(camera: Camera, width: int, height: int, dims, culling: bool = True,
                  rows: slice | None = None) -> np.ndarray:
    """Boolean (rows, width) mask of the pixels whose rays the RDP dispatches."""
    from .compiled import mask_into, mask_into_serial
    q0, q1 = (0, height) if rows is None else (rows.start or 0, min(rows.stop, height))
    keep = np.ones(max(q1 - q0, 0) * width, dtype=np.bool_)
    if culling:
        hi = np.asarray(dims, dtype=np.float64) - 1.0
        loop = mask_into if _threaded(rows, keep.size) else mask_into_serial
        loop(width, height, q0, q1, *camera_args(camera), hi, keep)
    return keep.reshape(max(q1 - q0, 0), width)


def screen_mask(camera: Camera, width: int, height: int, dims, culling: bool = True,
                chunk_pixels: int = 1 << 20) -> np.ndarray:
    """The whole screen's dispatch mask (height, width), built in bands of rows.

    Same result as ``dispatch_mask`` in one pass, but the float temporaries
    (origins, directions, slab parameters: ~100 bytes a pixel) are bounded by
    ``chunk_pixels`` instead of growing with the screen.
    """
    if not culling:
        return np.ones((height, width), dtype=bool)
    out = np.empty((height, width), dtype=bool)
    rows_per_chunk = max(1, chunk_pixels // max(width, 1))
    for q0 in range(0, height, rows_per_chunk):
        band = slice(q0, min(height, q0 + rows_per_chunk))
        out[band] = dispatch_mask(camera, width, height, dims, True, band)
    return out


def count_dispatched(camera: Camera, width: int, height: int, dims, culling: bool = True,
                     chunk_pixels: int = 1 << 20) -> int:
    """Number of dispatched rays, computed in bands of rows to bound memory."""
    if not culling:
        return width * height
    rows_per_chunk = max(1, chunk_pixels // max(width, 1))
    total = 0
    for q0 in range(0, height, rows_per_chunk):
        total += int(np.count_nonzero(
            dispatch_mask(camera, width, height, dims, True, slice(q0, q0 + rows_per_chunk))))
    return total


@dataclass(frozen=True)
class RaySetup:
    """What the RDP sends for each dispatched ray (arrays of length R, dispatch order).

    pixel:    flat pixel index q * width + c (row-major: the RDP's scan order)
    origin:   (R, 3) ray origins;  direction: (R, 3) unit directions
    axis:     principal axis (0 = x, 1 = y, 2 = z);  sign: +1 or -1 along it
    entry:    (R, 2) in-plane coordinates (b, c) on plane 0
    step:     (R, 2) in-plane increments per plane
    delta_d:  (R,) distance between consecutive samples along the ray
    t_near, t_far: (R,) the ray's parametric interval inside the closed box
    """
    width: int
    height: int
    pixel: np.ndarray
    origin: np.ndarray
    direction: np.ndarray
    axis: np.ndarray
    sign: np.ndarray
    entry: np.ndarray
    step: np.ndarray
    delta_d: np.ndarray
    t_near: np.ndarray
    t_far: np.ndarray

    def __len__(self) -> int:
        return int(self.pixel.shape[0])


def setup_rays(camera: Camera, width: int, height: int, dims, culling: bool = True,
               rows: slice | None = None) -> RaySetup:
    """Ray set-up for every dispatched pixel of the screen, in scan order.

    ``rows`` restricts it to a band of screen rows (pixel indices stay whole-screen ones).
    """
    from .compiled import setup_into, setup_into_serial
    q0, q1 = (0, height) if rows is None else (rows.start or 0, min(rows.stop, height))
    keep = dispatch_mask(camera, width, height, dims, culling, slice(q0, q1)).reshape(-1)
    idx = np.flatnonzero(keep)
    slot = np.full(keep.size, -1, dtype=np.int64)
    slot[idx] = np.arange(idx.size)
    r = idx.size
    origin, direction = np.empty((r, 3)), np.empty((r, 3))
    t_near, t_far, delta_d = np.empty(r), np.empty(r), np.empty(r)
    axis, sign = np.empty(r, dtype=np.int8), np.empty(r, dtype=np.int8)
    entry, step = np.empty((r, 2)), np.empty((r, 2))
    hi = np.asarray(dims, dtype=np.float64) - 1.0
    loop = setup_into if _threaded(rows, keep.size) else setup_into_serial
    loop(width, height, q0, q1, *camera_args(camera), hi, slot, origin, direction,
         t_near, t_far, axis, sign, entry, step, delta_d)
    return RaySetup(width=width, height=height, pixel=idx + q0 * width, origin=origin,
                    direction=direction, axis=axis, sign=sign, entry=entry, step=step,
                    delta_d=delta_d, t_near=t_near, t_far=t_far)
