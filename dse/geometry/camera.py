"""Camera basis and pixel rays (vectorised), under the project's normative conventions.

World coordinates are voxel indices.  Basis: f = normalize(look_at - eye),
r = normalize(f x up), u = r x f.  Pixel (column c, row q; row 0 at the top)
of a W x H screen has screen coordinates
``sx = (2(c + 0.5)/W - 1) * W/H`` and ``sy = 1 - 2(q + 0.5)/H``.
Perspective: origin = eye, direction = normalize(f + tan(fov/2) (sx r + sy u)).
Parallel: origin = eye + parallel_scale (sx r + sy u), direction = f.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Camera", "pixel_rays", "camera_from_config"]


@dataclass(frozen=True)
class Camera:
    """A resolved camera: eye, orthonormal basis (f, r, u) and projection."""
    eye: np.ndarray
    f: np.ndarray
    r: np.ndarray
    u: np.ndarray
    tan_half_fov: float
    parallel: bool
    parallel_scale: float

    @classmethod
    def look(cls, eye, look_at, up=(0.0, 0.0, 1.0), fov_deg: float = 30.0,
             projection: str = "perspective", parallel_scale: float | None = None) -> "Camera":
        eye = np.asarray(eye, dtype=np.float64)
        f = np.asarray(look_at, dtype=np.float64) - eye
        f = f / np.linalg.norm(f)
        r = np.cross(f, np.asarray(up, dtype=np.float64))
        r = r / np.linalg.norm(r)
        u = np.cross(r, f)
        return cls(eye=eye, f=f, r=r, u=u, tan_half_fov=float(np.tan(np.radians(fov_deg) / 2)),
                   parallel=(projection == "parallel"),
                   parallel_scale=float(parallel_scale or 0.0))


def camera_from_config(cam) -> Camera:
    """A :class:`Camera` from a validated ``CameraCfg``."""
    return Camera.look(cam.eye, cam.look_at, cam.up, cam.fov_deg, cam.projection,
                       cam.parallel_scale)


def pixel_rays(camera: Camera, width: int, height: int, rows: slice | None = None):
    """Origins and unit directions of the pixel rays, shape (rows, width, 3), float64.

    ``rows`` selects a band of screen rows (for processing large screens in chunks).
    """
    from .compiled import pixel_rays_into
    q0, q1 = (0, height) if rows is None else (rows.start or 0, min(rows.stop, height))
    origins = np.empty((max(q1 - q0, 0), width, 3))
    dirs = np.empty_like(origins)
    pixel_rays_into(width, height, q0, q1, camera.eye, camera.f, camera.r, camera.u,
                    camera.tan_half_fov, camera.parallel, camera.parallel_scale, origins, dirs)
    return origins, dirs
