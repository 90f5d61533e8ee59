"""The scene file (``models/scenes/*.yaml``): camera, volume source, transfer function.

For timing only the geometry matters (camera and volume dimensions); the
volume's voxels and the transfer function are read by the renderer alone.
Conventions are normative and documented in ``docs/conventions.md``.
"""

from __future__ import annotations

import math
from typing import Literal, Optional, Union

from pydantic import Field, model_validator

from .base import Node, Rule

__all__ = ["SceneConfig", "CameraCfg", "VolumeSource", "TransferCfg", "SCENE_SCHEMA_VERSION"]

SCENE_SCHEMA_VERSION = 1

Vec3 = tuple[float, float, float]


def _norm(v) -> float:
    return math.sqrt(sum(float(c) * float(c) for c in v))


class CameraCfg(Node):
    """Camera in world coordinates (voxel indices)."""
    eye: Vec3
    look_at: Vec3
    up: Vec3 = (0.0, 0.0, 1.0)
    fov_deg: float = Field(30.0, gt=0, lt=180, description="full vertical field of view")
    projection: Literal["perspective", "parallel"] = "perspective"
    parallel_scale: Optional[float] = Field(
        None, gt=0, description="half the screen height in world units (parallel only)")

    @model_validator(mode="after")
    def _check_geometry(self) -> "CameraCfg":
        f = [a - b for a, b in zip(self.look_at, self.eye)]
        fn = _norm(f)
        if fn == 0 or not math.isfinite(fn):
            raise Rule("eye", list(self.eye), "equals camera.look_at: the view direction is "
                       "undefined")
        un = _norm(self.up)
        if un == 0:
            raise Rule("up", list(self.up), "must not be the zero vector")
        cross = (f[1] * self.up[2] - f[2] * self.up[1],
                 f[2] * self.up[0] - f[0] * self.up[2],
                 f[0] * self.up[1] - f[1] * self.up[0])
        if _norm(cross) <= 1e-12 * fn * un:
            raise Rule("up", list(self.up), "is parallel to the view direction "
                       f"{[round(c, 6) for c in f]}; choose an up vector across it")
        if self.projection == "parallel" and self.parallel_scale is None:
            raise Rule("parallel_scale", None, "is required when camera.projection is parallel")
        return self


class VolumeSource(Node):
    """Where the volume comes from: dimensions only, a file, or a generator."""
    dims: Optional[tuple[int, int, int]] = Field(
        None, description="voxels along x, y, z (enough for timing)")
    path: Optional[str] = Field(None, description="a volume file, relative to the scene file")
    array: Optional[str] = Field(None, description="the point-data array to use")
    window: Optional[tuple[float, float]] = Field(
        None, description="[lo, hi]: data values mapped linearly to voxel values 0 ... 255")
    synthetic: Optional[str] = Field(None, description="a generator name")
    size: Optional[Union[int, tuple[int, int, int]]] = Field(
        None, description="generator output size in voxels (one edge, or [nx, ny, nz])")
    params: Optional[dict[str, Union[float, int, str, bool, list]]] = Field(
        None, description="generator parameters (validated by the generator)")

    @model_validator(mode="after")
    def _one_source(self) -> "VolumeSource":
        given = [k for k in ("dims", "path", "synthetic") if getattr(self, k) is not None]
        if not given:
            raise Rule("", None, "needs one of dims, path or synthetic")
        if "path" in given and "synthetic" in given:
            raise Rule("synthetic", self.synthetic, "volume.path and volume.synthetic exclude "
                       "each other; give one")
        if self.dims is not None and any(d < 1 for d in self.dims):
            raise Rule("dims", list(self.dims), "every dimension must be >= 1")
        if self.window is not None and not self.window[0] < self.window[1]:
            raise Rule("window", list(self.window), "must be [lo, hi] with lo < hi")
        if self.synthetic is None and (self.size is not None or self.params is not None):
            raise Rule("size" if self.size is not None else "params",
                       self.size if self.size is not None else self.params,
                       "belongs to volume.synthetic, which is not given")
        return self


class TransferCfg(Node):
    """Transfer function: piecewise-linear control points over voxel values 0 ... 255."""
    color: tuple[tuple[float, float, float, float], ...] = ((0, 1, 1, 1), (255, 1, 1, 1))
    opacity: tuple[tuple[float, float], ...] = ((0, 0.0), (255, 0.05))
    model: Literal["value", "difference"] = "value"
    k_mode: Literal["translucent", "premultiplied"] = "translucent"

    @model_validator(mode="after")
    def _points(self) -> "TransferCfg":
        for name, pts, lo_hi in (("color", self.color, (1, 4)), ("opacity", self.opacity, (1, 2))):
            if len(pts) < 1:
                raise Rule(name, [], "needs at least one control point")
            prev = -math.inf
            for i, p in enumerate(pts):
                if not 0 <= p[0] <= 255:
                    raise Rule(f"{name}[{i}]", list(p), "the voxel value must be in 0 ... 255")
                if p[0] <= prev:
                    raise Rule(f"{name}[{i}]", list(p), "control points must be in strictly "
                               f"increasing order of voxel value (previous: {prev})")
                prev = p[0]
                for c in p[lo_hi[0]:lo_hi[1]]:
                    if not 0 <= c <= 1:
                        raise Rule(f"{name}[{i}]", list(p), "colour and opacity values must be in 0 ... 1")
        return self


class SceneConfig(Node):
    """A scene: what the camera sees."""
    schema_version: int = Field(SCENE_SCHEMA_VERSION, ge=1, le=SCENE_SCHEMA_VERSION)
    name: str = "scene"
    description: str = ""
    camera: CameraCfg
    volume: VolumeSource
    transfer: TransferCfg = TransferCfg()
