"""The screen processor's filters: depth-gradient shading and histogram equalisation.

Both work on the finished screen (pixel values and Z values), as the SP does, and
both are off unless the scene's ``sp`` section turns them on.

Depth-gradient shading: the Z image's screen-space gradient (central differences,
one-sided next to a pixel without Z) is turned into world units by the size of
one pixel at that depth (2 Z tan(fov/2) / height in perspective, 2 parallel_scale /
height in parallel projection); the surface normal in camera coordinates (right,
up, towards the viewer) is normalize(dZ/dx, dZ/dy, 1) and each pixel with a Z is
multiplied by ``ambient + (1 - ambient) max(0, n . light)``.

Histogram equalisation: the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of the
pixels with Y > 0 is quantised to 8 bits, equalised with the classic CDF mapping
(cdf(Y) - cdf_min) / (N - cdf_min), and each such pixel's RGB is scaled by Y' / Y
and clipped to [0, 1]; black pixels stay black.
"""

from __future__ import annotations

import numpy as np

__all__ = ["depth_gradient_shading", "histogram_equalize", "apply_screen_filters"]

LUMA = np.array([0.2126, 0.7152, 0.0722])


def _central(z: np.ndarray, axis: int) -> np.ndarray:
    """dZ per pixel along ``axis`` (central where both neighbours have Z, else one-sided)."""
    fin = np.isfinite(z)
    zf = np.where(fin, z, 0.0)
    fwd = np.zeros_like(zf)
    bwd = np.zeros_like(zf)
    ok_f = np.zeros_like(fin)
    ok_b = np.zeros_like(fin)
    sl = [slice(None)] * 2
    lo, hi = list(sl), list(sl)
    lo[axis], hi[axis] = slice(0, -1), slice(1, None)
    lo, hi = tuple(lo), tuple(hi)
    fwd[lo] = zf[hi] - zf[lo]
    ok_f[lo] = fin[hi] & fin[lo]
    bwd[hi] = zf[hi] - zf[lo]
    ok_b[hi] = fin[hi] & fin[lo]
    both = ok_f & ok_b
    return np.where(both, 0.5 * (fwd + bwd), np.where(ok_f, fwd, np.where(ok_b, bwd, 0.0)))


def depth_gradient_shading(rgb: np.ndarray, z: np.ndarray, camera, ambient: float,
                           light) -> np.ndarray:
    """``rgb`` shaded by the normal estimated from the Z image (a new array)."""
    height = z.shape[0]
    fin = np.isfinite(z)
    if camera.parallel:
        pix = np.full(z.shape, 2.0 * camera.parallel_scale / height)
    else:
        pix = 2.0 * np.where(fin, z, 0.0) * camera.tan_half_fov / height
    pix = np.where(pix > 0, pix, 1.0)
    dzdx = _central(z, 1) / pix
    dzdy = -_central(z, 0) / pix          # rows run downwards, screen y upwards
    nrm = np.stack([dzdx, dzdy, np.ones_like(dzdx)], axis=-1)
    nrm /= np.linalg.norm(nrm, axis=-1, keepdims=True)
    l = np.asarray(light, dtype=np.float64)
    l = l / np.linalg.norm(l)
    shade = ambient + (1.0 - ambient) * np.maximum(0.0, nrm @ l)
    shade = np.where(fin, shade, 1.0)
    return rgb * shade[..., None]


def histogram_equalize(rgb: np.ndarray) -> np.ndarray:
    """Luminance histogram equalisation over the non-black pixels (a new array)."""
    y = rgb @ LUMA
    lit = y > 0
    out = rgb.copy()
    count = int(np.count_nonzero(lit))
    if count == 0:
        return out
    y8 = np.clip(np.floor(255.0 * y[lit] + 0.5), 0, 255).astype(np.int64)
    cdf = np.cumsum(np.bincount(y8, minlength=256))
    cdf_min = int(cdf[cdf > 0][0])
    if count > cdf_min:
        y_new = (cdf[y8] - cdf_min) / float(count - cdf_min)
    else:                                   # one luminance level only: leave it
        y_new = y8 / 255.0
    out[lit] = np.clip(rgb[lit] * (y_new / y[lit])[:, None], 0.0, 1.0)
    return out


def apply_screen_filters(rgb: np.ndarray, z: np.ndarray, camera, sp_cfg) -> np.ndarray:
    """The SP's filters as the scene's ``sp`` section asks (shading first, then equalisation)."""
    if sp_cfg.depth_shading:
        rgb = depth_gradient_shading(rgb, z, camera, sp_cfg.ambient, sp_cfg.light)
    if sp_cfg.histogram_equalization:
        rgb = histogram_equalize(rgb)
    return rgb
