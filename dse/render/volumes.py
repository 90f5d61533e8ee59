"""Volumes as the renderer sees them: uint8 voxels indexed [x, y, z], and the VMU banks.

World coordinates are voxel indices: voxel (x, y, z) sits at point (x, y, z) and
the volume occupies the closed box [0, nx-1] x [0, ny-1] x [0, nz-1].  A file's
grid spacing is recorded but not used: the machine's voxels are unit cubes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Volume", "window_to_uint8", "synthetic_volume", "machine_banks", "machine_banks_flat",
           "stack_flat", "MIN_EDGE"]

#: The smallest edge a volume may have (trilinear and bilinear need two voxels).
MIN_EDGE = 2


@dataclass(frozen=True)
class Volume:
    """Voxel values (uint8, C order, ``data[x, y, z]``) and where they came from."""
    data: np.ndarray
    name: str = "volume"
    source: str = ""
    spacing: tuple[float, float, float] = (1.0, 1.0, 1.0)
    window: tuple[float, float] | None = None
    info: dict = field(default_factory=dict)

    @property
    def dims(self) -> tuple[int, int, int]:
        return tuple(int(d) for d in self.data.shape)


def window_to_uint8(values: np.ndarray, window) -> np.ndarray:
    """Map data values linearly so that window[0] -> 0 and window[1] -> 255.

    v = round(255 (x - lo) / (hi - lo)) with halves upward, clipped to 0 ... 255.
    """
    lo, hi = float(window[0]), float(window[1])
    u = (np.asarray(values, dtype=np.float64) - lo) * (255.0 / (hi - lo))
    return np.clip(np.floor(u + 0.5), 0, 255).astype(np.uint8)


def synthetic_volume(vol_cfg, source: str = "(scene)") -> Volume:
    """The volume of a ``volume.synthetic`` source (validated VolumeSource) of the size
    :func:`dse.geometry.view.synthetic_dims` reads; InputError without a size or when it
    does not fit this computer's memory."""
    from ..geometry.view import synthetic_dims
    from .budget import check_volume_memory
    from .synthetic import generate
    dims = synthetic_dims(vol_cfg, source)
    check_volume_memory(dims, source)
    params = vol_cfg.generator_params()
    data = generate(vol_cfg.synthetic, dims, params)
    return Volume(data=data, name=vol_cfg.synthetic, source=f"synthetic:{vol_cfg.synthetic}",
                  info={"generator": vol_cfg.synthetic, "params": params.model_dump(mode="json")})


def machine_banks(data: np.ndarray):
    """The three copies of the volume the VMU banks hold, one per principal axis.

    Bank a is indexed ``[b, c, i]`` with (b, c) the in-plane axes of a and i the
    plane: the plane index varies fastest, so one ray's samples on consecutive
    planes are near in memory (the software analogue of the X, Y and Z banks).
    The three are views of one buffer (:func:`machine_banks_flat` gives it too).
    """
    return machine_banks_flat(data)[2]


def machine_banks_flat(data: np.ndarray) -> tuple:
    """(buffer, offsets, banks): the three banks of :func:`machine_banks` stored one after
    another in one buffer, bank a from ``buffer[offsets[a]]``."""
    return stack_flat([data.transpose(1, 2, 0), data.transpose(0, 2, 1), data])


def stack_flat(arrays) -> tuple:
    """Arrays stored one after another in one C-ordered buffer: (buffer, offsets (int64),
    views of the buffer shaped as the arrays)."""
    sizes = [a.size for a in arrays]
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    flat = np.empty(int(sum(sizes)), dtype=np.result_type(*arrays))
    views = []
    for a, o in zip(arrays, offsets):
        v = flat[o:o + a.size].reshape(a.shape)
        v[...] = a
        views.append(v)
    return flat, offsets, tuple(views)
