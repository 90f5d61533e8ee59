"""The reference renderer: what a correct rendering of the scene looks like.

Float64 ray casting through the same camera and pixel rays as the machine, over
the closed box [0, n-1]^3 only, with trilinear interpolation (voxels outside the
volume count as 0), a uniform step per ray of at most ``render.reference_step``
(each ray's interval is cut into equal steps sampled at their midpoints), the
exact opacity correction (1 - opacity)^h per step and the control-point transfer
functions evaluated at the interpolated value.  It shares no code with the
emulator's datapath.  The SP filters the scene asks for are applied as for the
machine, so that the two images stay comparable.
"""

from __future__ import annotations

import time

import numpy as np

from ..config.scene import SceneConfig
from ..geometry.box import slab_interval
from ..geometry.camera import Camera, camera_from_config, pixel_rays
from .image import RenderImage
from .masks import apply_masks
from .transfer import build_transfer
from .volumes import Volume

__all__ = ["render_reference"]


def render_reference(scene: SceneConfig, volume: Volume, width: int, height: int,
                     camera: Camera | None = None, step: float | None = None) -> RenderImage:
    """The reference image (a RenderImage) of ``scene`` with ``volume``'s voxels on a
    ``width`` x ``height`` screen, through ``camera`` (the scene's by default), with steps
    at most ``step`` long (``render.reference_step`` by default).  InputError when the
    screen is too large for this computer's memory."""
    from .compiled import reference_rays
    from .budget import check_image_memory
    from .sp import apply_screen_filters

    check_image_memory(width, height)
    t_start = time.perf_counter()
    cam = camera if camera is not None else camera_from_config(scene.camera)
    h_max = float(step if step is not None else scene.render.reference_step)
    data = apply_masks(volume.data, scene.masks)
    t = build_transfer(scene.transfer)
    origins, dirs = pixel_rays(cam, width, height)
    origins = origins.reshape(-1, 3)
    dirs = dirs.reshape(-1, 3)
    t_near, t_far = slab_interval(origins, dirs, np.asarray(volume.dims, dtype=np.float64) - 1)
    hit = (t_far > 0.0) & (t_far >= np.maximum(t_near, 0.0))
    pix = np.flatnonzero(hit)
    o, d = np.ascontiguousarray(origins[pix]), np.ascontiguousarray(dirs[pix])
    delta_d = np.linalg.norm(d, axis=1) / np.max(np.abs(d), axis=1)
    n = len(pix)
    out_rgb = np.zeros((n, 3))
    out_z = np.full(n, np.inf)
    out_samples = np.zeros(n, dtype=np.int64)
    cp, op = t.color_points, t.opacity_points
    reference_rays(np.ascontiguousarray(data), o, d, np.ascontiguousarray(t_near[pix]),
                   np.ascontiguousarray(t_far[pix]), h_max, delta_d,
                   np.ascontiguousarray(cp[:, 0]), np.ascontiguousarray(cp[:, 1]),
                   np.ascontiguousarray(cp[:, 2]), np.ascontiguousarray(cp[:, 3]),
                   np.ascontiguousarray(op[:, 0]), np.ascontiguousarray(op[:, 1]),
                   t.difference, t.premultiplied, out_rgb, out_z, out_samples)
    rgb = np.zeros((height * width, 3))
    z = np.full(height * width, np.inf)
    rgb[pix] = out_rgb
    z[pix] = out_z
    rgb = apply_screen_filters(rgb.reshape(height, width, 3), z.reshape(height, width), cam,
                               scene.sp)
    return RenderImage(rgb=rgb, z=z.reshape(height, width), renderer="reference",
                       rays_dispatched=n, samples=int(out_samples.sum()),
                       wall_s=time.perf_counter() - t_start,
                       info={"reference_step": h_max})
