"""The VMU's mask-bit memory: which voxels read as 0 (cut planes and boxes).

A mask is decided per voxel, at the voxel's centre (integer coordinates), once,
as the machine sets its mask bits before a frame.  A masked voxel then reads as
value 0 in every model (discrete, continuous, reference) exactly as a voxel
outside the volume does; how visible that is depends on the LUT entry of 0.
"""

from __future__ import annotations

import numpy as np

__all__ = ["mask_bits", "apply_masks"]


def mask_bits(dims, masks) -> np.ndarray:
    """Boolean (nx, ny, nz): True where a voxel is masked by any of ``masks`` (MaskCfg)."""
    dims = tuple(int(d) for d in dims)
    out = np.zeros(dims, dtype=bool)
    if not masks:
        return out
    ax = [np.arange(d, dtype=np.float64) for d in dims]
    x, y, z = ax[0][:, None, None], ax[1][None, :, None], ax[2][None, None, :]
    for m in masks:
        if m.type == "plane":
            p, nrm = m.point, m.normal
            side = (x - p[0]) * nrm[0] + (y - p[1]) * nrm[1] + (z - p[2]) * nrm[2]
            out |= side > 0.0
        else:
            inside = ((x >= m.lo[0]) & (x <= m.hi[0]) & (y >= m.lo[1]) & (y <= m.hi[1])
                      & (z >= m.lo[2]) & (z <= m.hi[2]))
            out |= ~inside if m.invert else inside
    return out


def apply_masks(data: np.ndarray, masks) -> np.ndarray:
    """``data`` with every masked voxel set to 0 (a new array; ``data`` itself is untouched)."""
    if not masks:
        return data
    bits = mask_bits(data.shape, masks)
    out = data.copy()
    out[bits] = 0
    return out
