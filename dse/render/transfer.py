"""Transfer functions: control points -> the c/alpha LUT and its step-length corrected tables.

Conventions (normative, see docs/renderer.md):

* ``transfer.color`` points ``[value, r, g, b]`` and ``transfer.opacity`` points
  ``[value, opacity]`` are joined piecewise linearly over voxel values 0 ... 255
  and held constant beyond the first and last point.
* Opacity is per unit distance; the LUT holds *transparency* alpha = 1 - opacity,
  and a step of length d has transparency alpha' = alpha ** d.
* The 256-entry LUT holds the function at the integer voxel values.
* ``lut.delta_d_levels = L``: Delta-d in [1, sqrt 3] is cut into L equal bins and a
  ray uses the table made for the centre of the bin its Delta-d falls in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config.scene import TransferCfg

__all__ = ["TransferTables", "build_transfer", "eval_color", "eval_opacity",
           "delta_d_level_values", "delta_d_level_index", "SQRT3", "LUT_SIZE"]

LUT_SIZE = 256
SQRT3 = math.sqrt(3.0)


@dataclass(frozen=True)
class TransferTables:
    """A scene's transfer function, as the LUT sees it and as control points.

    color:         (256, 3) colour c(v) at the integer voxel values
    transparency:  (256,) alpha(v) = 1 - opacity(v), per unit distance
    color_points:  (m, 4) control points [value, r, g, b] (for exact evaluation)
    opacity_points:(k, 2) control points [value, opacity]
    difference:    True for the ``difference`` model (alpha indexed by |v_i - v_prev|)
    premultiplied: True for ``k_mode: premultiplied`` (K = c * Delta-d)
    """
    color: np.ndarray
    transparency: np.ndarray
    color_points: np.ndarray
    opacity_points: np.ndarray
    difference: bool
    premultiplied: bool

    @property
    def null_alpha(self) -> np.ndarray:
        """(256,) bool: LUT entries that are exactly transparent (opacity 0) for any Delta-d."""
        return self.transparency == 1.0

    @property
    def zero_color(self) -> np.ndarray:
        """(256,) bool: LUT entries whose colour is exactly black."""
        return np.all(self.color == 0.0, axis=1)

    @property
    def zero_is_null(self) -> bool:
        """Whether a sample of value 0 (out of the volume, masked) adds exactly nothing.

        Only then may out-of-volume planes be skipped without changing the image.
        """
        alpha_null = bool(self.null_alpha[0])
        return alpha_null and (not self.premultiplied or bool(self.zero_color[0]))


def eval_color(points: np.ndarray, v) -> np.ndarray:
    """Piecewise-linear colour at voxel value(s) ``v``; shape (..., 3)."""
    v = np.asarray(v, dtype=np.float64)
    return np.stack([np.interp(v, points[:, 0], points[:, k]) for k in (1, 2, 3)], axis=-1)


def eval_opacity(points: np.ndarray, v) -> np.ndarray:
    """Piecewise-linear opacity per unit distance at voxel value(s) ``v``."""
    return np.interp(np.asarray(v, dtype=np.float64), points[:, 0], points[:, 1])


def build_transfer(cfg: TransferCfg) -> TransferTables:
    """The LUT contents of a validated transfer function."""
    cp = np.asarray(cfg.color, dtype=np.float64).reshape(-1, 4)
    op = np.asarray(cfg.opacity, dtype=np.float64).reshape(-1, 2)
    v = np.arange(LUT_SIZE, dtype=np.float64)
    color = np.ascontiguousarray(eval_color(cp, v))
    transparency = np.ascontiguousarray(1.0 - eval_opacity(op, v))
    return TransferTables(color=color, transparency=transparency, color_points=cp,
                          opacity_points=op, difference=cfg.model == "difference",
                          premultiplied=cfg.k_mode == "premultiplied")


def delta_d_level_values(levels: int) -> np.ndarray:
    """The Delta-d each of ``levels`` tables is made for: the centres of equal bins of [1, sqrt 3]."""
    k = np.arange(levels, dtype=np.float64)
    return 1.0 + (SQRT3 - 1.0) * (k + 0.5) / levels


def delta_d_level_index(delta_d: np.ndarray, levels: int) -> np.ndarray:
    """The table each ray's Delta-d selects (bins of equal width over [1, sqrt 3])."""
    u = (np.asarray(delta_d, dtype=np.float64) - 1.0) / (SQRT3 - 1.0) * levels
    return np.clip(np.floor(u), 0, levels - 1).astype(np.int64)
