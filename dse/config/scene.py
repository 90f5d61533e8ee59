"""The scene file (``models/scenes/*.yaml``): camera, volume source, transfer function.

For timing only the geometry matters (camera and volume dimensions); the
volume's voxels and the transfer function are read by the renderer alone.
Conventions are normative and documented in ``docs/conventions.md``: world
coordinates are voxel indices, a voxel's value is one byte (0 ... 255) after the
volume's ``window``, and a relative volume path is relative to the scene file.
Nothing here reads the volume: :mod:`dse.geometry.view` reads a file's header for
its dimensions, :mod:`dse.io.volume` its voxels.
"""

from __future__ import annotations

import math
from typing import Literal, Optional, Union

from pydantic import Field, model_validator

from .base import Node, Rule

__all__ = ["SceneConfig", "CameraCfg", "VolumeSource", "TransferCfg", "SCENE_SCHEMA_VERSION",
           "MaskCfg", "ScreenFilterCfg", "RenderOptions", "SphereParams", "BlobsParams",
           "MarschnerLobbParams", "GENERATOR_PARAMS", "PYVISTA_EXAMPLES_PREFIX"]

#: The scene file format's version; a file with a larger ``schema_version`` is refused.
SCENE_SCHEMA_VERSION = 1

Vec3 = tuple[float, float, float]


def _norm(v) -> float:
    """The Euclidean length of a 3-vector."""
    return math.sqrt(sum(float(c) * float(c) for c in v))


class CameraCfg(Node):
    """Camera in world coordinates (voxel indices: voxel (i, j, k) is at (i, j, k)).

    ``eye`` looks at ``look_at``; ``up`` must not be parallel to the view direction.
    A perspective camera spans ``fov_deg`` vertically; a parallel one needs
    ``parallel_scale``, half the screen's height in voxels.
    """
    eye: Vec3
    look_at: Vec3
    up: Vec3 = (0.0, 0.0, 1.0)
    fov_deg: float = Field(30.0, gt=0, lt=180, description="full vertical field of view")
    projection: Literal["perspective", "parallel"] = "perspective"
    parallel_scale: Optional[float] = Field(
        None, gt=0, description="half the screen height in world units (parallel only)")

    @model_validator(mode="after")
    def _check_geometry(self) -> "CameraCfg":
        """A view direction exists, ``up`` is across it, a parallel camera has its scale."""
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


#: ``volume.path: pyvista-examples:NAME`` names a file shipped in pyvista's
#: ``examples`` package folder (a scene cannot hold an absolute site-packages path).
PYVISTA_EXAMPLES_PREFIX = "pyvista-examples:"


class SphereParams(Node):
    """``synthetic: sphere``: a ball with a linear edge ramp (values in voxel units)."""
    radius: Optional[float] = Field(
        None, gt=0, description="voxels; default 0.35 * (smallest edge - 1)")
    center: Optional[Vec3] = Field(None, description="voxel coordinates; default the grid centre")
    edge_width: float = Field(2.0, gt=0, le=1000, description="voxels over which the value "
                                                              "ramps from inside to outside")
    inside: int = Field(255, ge=0, le=255, description="voxel value at the centre")
    outside: int = Field(0, ge=0, le=255, description="voxel value far outside")


class BlobsParams(Node):
    """``synthetic: blobs``: a sum of Gaussian blobs, scaled so its maximum is ``peak``."""
    count: int = Field(6, ge=1, le=1000, description="number of blobs")
    seed: int = Field(1, ge=0, description="seed of the generator placing the blobs")
    sigma_min: float = Field(0.05, gt=0, le=1, description="smallest blob sigma, as a "
                                                           "fraction of the smallest edge")
    sigma_max: float = Field(0.15, gt=0, le=1, description="largest blob sigma, same unit")
    peak: int = Field(255, ge=1, le=255, description="voxel value of the field's maximum")

    @model_validator(mode="after")
    def _sigmas(self) -> "BlobsParams":
        """``sigma_min <= sigma_max``."""
        if self.sigma_min > self.sigma_max:
            raise Rule("sigma_min", self.sigma_min, f"must be <= sigma_max = {self.sigma_max}")
        return self


class MarschnerLobbParams(Node):
    """``synthetic: marschner-lobb``: Marschner & Lobb's (1994) test signal on [-1, 1]^3."""
    f_m: float = Field(6.0, gt=0, le=1000, description="modulation frequency f_M")
    alpha: float = Field(0.25, gt=0, le=1000, description="modulation amplitude alpha")


#: generator name -> its parameter schema
GENERATOR_PARAMS = {"sphere": SphereParams, "blobs": BlobsParams,
                    "marschner-lobb": MarschnerLobbParams}


class VolumeSource(Node):
    """Where the volume comes from: dimensions only, a file, or a generator.

    At least one of ``dims`` (enough for timing), ``path`` (a volume file, or
    ``pyvista-examples:NAME``) and ``synthetic`` (a generator of
    :data:`GENERATOR_PARAMS`, with its ``size`` and ``params``); ``path`` and
    ``synthetic`` exclude each other.  ``window`` maps data values onto voxel values.
    """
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
        """One source, its keys only, a known generator with valid parameters."""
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
        if self.synthetic is not None:
            if self.synthetic not in GENERATOR_PARAMS:
                raise Rule("synthetic", self.synthetic, "unknown generator; known: "
                           + ", ".join(sorted(GENERATOR_PARAMS)))
            if self.size is not None:
                sizes = (self.size,) if isinstance(self.size, int) else self.size
                if any(not 2 <= e <= 4096 for e in sizes):
                    raise Rule("size", self.size, "every edge must be in 2 ... 4096 voxels")
            self.generator_params()   # raises Rule on a bad parameter
        if self.path is not None and self.path.startswith(PYVISTA_EXAMPLES_PREFIX):
            name = self.path[len(PYVISTA_EXAMPLES_PREFIX):]
            if not name or "/" in name or "\\" in name or name.startswith("."):
                raise Rule("path", self.path, f"must be {PYVISTA_EXAMPLES_PREFIX}FILE with a "
                           "plain file name, e.g. pyvista-examples:frog_tissues.vti")
        return self

    def generator_params(self):
        """The generator's parameters as its typed schema (a :data:`GENERATOR_PARAMS` node,
        defaults filled in), or None without a generator.  A bad parameter raises
        :class:`Rule` at ``params.KEY``."""
        if self.synthetic is None:
            return None
        import json
        from pydantic import ValidationError
        schema = GENERATOR_PARAMS[self.synthetic]
        try:
            return schema.model_validate_json(json.dumps(self.params or {}))
        except ValidationError as exc:
            err = exc.errors(include_url=False)[0]
            loc = ".".join(str(p) for p in err.get("loc", ()) if not str(p).startswith(
                ("function-", "constrained-")) and p not in ("int", "float", "none"))
            key = f"params.{loc}" if loc else "params"
            if err.get("type") == "extra_forbidden":
                allowed = ", ".join(schema.model_fields)
                raise Rule(key, err.get("input"), f"unknown parameter of generator "
                           f"{self.synthetic}; allowed: {allowed}") from None
            cause = (err.get("ctx") or {}).get("error")
            if isinstance(cause, Rule):
                raise Rule(f"params.{cause.key}", cause.value, cause.rule) from None
            from .base import _rule
            raise Rule(key, err.get("input"), _rule(err)) from None


class TransferCfg(Node):
    """Transfer function: piecewise-linear control points over voxel values 0 ... 255.

    ``color`` points are (value, r, g, b), ``opacity`` points (value, alpha), values
    strictly increasing in 0 ... 255, colours and opacities in 0 ... 1.  ``model``
    picks what the LUT is indexed by; ``k_mode`` how colour and opacity combine.
    """
    color: tuple[tuple[float, float, float, float], ...] = ((0, 1, 1, 1), (255, 1, 1, 1))
    opacity: tuple[tuple[float, float], ...] = ((0, 0.0), (255, 0.05))
    model: Literal["value", "difference"] = "value"
    k_mode: Literal["translucent", "premultiplied"] = "translucent"

    @model_validator(mode="after")
    def _points(self) -> "TransferCfg":
        """At least one control point each, in increasing voxel value, values in range."""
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


class MaskCfg(Node):
    """One mask of the VMU's mask-bit memory: the voxels it selects read as 0 (transparent).

    ``type: plane``: a cut plane; voxels whose centre x satisfies
    ``(x - point) . normal > 0`` (the side the normal points to) are masked.
    ``type: box``: voxels whose centre lies in the closed box [lo, hi] are masked
    (``invert: true``: those outside it are).
    """
    type: Literal["plane", "box"]
    point: Optional[Vec3] = None
    normal: Optional[Vec3] = None
    lo: Optional[Vec3] = None
    hi: Optional[Vec3] = None
    invert: bool = False

    @model_validator(mode="after")
    def _fields(self) -> "MaskCfg":
        """A plane has point and normal (non-zero); a box has lo <= hi; nothing else."""
        need = ("point", "normal") if self.type == "plane" else ("lo", "hi")
        other = ("lo", "hi") if self.type == "plane" else ("point", "normal")
        for k in need:
            if getattr(self, k) is None:
                raise Rule(k, None, f"is required for a {self.type} mask")
        for k in other:
            if getattr(self, k) is not None:
                raise Rule(k, list(getattr(self, k)), f"does not belong to a {self.type} mask "
                           f"(it takes {' and '.join(need)})")
        if self.type == "plane":
            if self.invert:
                raise Rule("invert", True, "applies to box masks only (flip the normal "
                           "to mask the other side of a plane)")
            if _norm(self.normal) == 0:
                raise Rule("normal", list(self.normal), "must not be the zero vector")
        elif any(a > b for a, b in zip(self.lo, self.hi)):
            raise Rule("lo", list(self.lo), f"must be <= hi = {list(self.hi)} on every axis")
        return self


class ScreenFilterCfg(Node):
    """The SP's filters (both off unless the scene asks for them)."""
    depth_shading: bool = Field(False, description="depth-gradient shading from the Z image")
    ambient: float = Field(0.25, ge=0, le=1, description="shading floor: shade = ambient + "
                                                         "(1 - ambient) max(0, n . light)")
    light: Vec3 = Field((0.0, 0.0, 1.0), description="light direction in camera coordinates "
                                                     "(right, up, towards the viewer)")
    histogram_equalization: bool = Field(False, description="equalise the luminance histogram")

    @model_validator(mode="after")
    def _light(self) -> "ScreenFilterCfg":
        """The light direction is not the zero vector."""
        if _norm(self.light) == 0:
            raise Rule("light", list(self.light), "must not be the zero vector")
        return self


class RenderOptions(Node):
    """Renderer options: approximations (off by default) and the reference's step."""
    early_ray_termination: Optional[float] = Field(
        None, gt=0, le=1, description="stop a ray once its accumulated opacity reaches this "
                                      "(null: off; the machine has no such stop)")
    empty_space_skipping: Optional[float] = Field(
        None, gt=0, lt=1, description="treat samples whose step opacity 1 - alpha' is below "
                                      "this as empty (null: off; only exactly transparent "
                                      "samples are skipped)")
    reference_step: float = Field(0.25, gt=0, le=1, description="the reference renderer's "
                                                                "largest step along a ray, "
                                                                "in voxels")


class SceneConfig(Node):
    """A scene: what the camera sees (a camera, a volume, its transfer function, masks,
    the SP's filters and the renderer's options).  Only the camera and the volume's
    dimensions affect timing."""
    schema_version: int = Field(SCENE_SCHEMA_VERSION, ge=1, le=SCENE_SCHEMA_VERSION)
    name: str = "scene"
    description: str = ""
    camera: CameraCfg
    volume: VolumeSource
    transfer: TransferCfg = TransferCfg()
    masks: tuple[MaskCfg, ...] = ()
    sp: ScreenFilterCfg = ScreenFilterCfg()
    render: RenderOptions = RenderOptions()
