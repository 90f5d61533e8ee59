"""A scene as the timing tiers see it: a camera and the volume's box, no voxels.

:func:`resolve_geometry` is the one way from a scene (or none: the standard view of
:data:`STANDARD_VIEW`) to a :class:`SceneGeometry`, checked against the machine's volume
memory; :func:`scene_dims` reads the volume's size (given, generated or from a file's
header), which ``dse validate`` reads the same way, and :func:`synthetic_dims` a generated
volume's, the size the renderer generates; :func:`check_volume_fits` is the memory check
the renderer makes too.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config.machine import MachineConfig
from ..config.scene import SceneConfig
from ..errors import InputError
from .camera import Camera, camera_from_config

__all__ = ["SceneGeometry", "standard_scene", "scene_geometry", "resolve_geometry",
           "check_volume_fits", "scene_dims", "synthetic_dims", "STANDARD_VIEW"]

#: The standard view (used when no scene is given): the whole n^3 volume seen
#: obliquely from eye = centre + 3.2 n * normalize(1, -0.75, 0.5), z up,
#: 30 degree vertical field of view, perspective.  For n = 512 on a 512 x 512
#: screen, 57.3 % of the pixel rays meet the volume.
STANDARD_VIEW = {"direction": (1.0, -0.75, 0.5), "distance_per_n": 3.2, "fov_deg": 30.0}


def standard_scene(n: int) -> SceneConfig:
    """The documented standard view (:data:`STANDARD_VIEW`) of an n^3 volume, as a
    SceneConfig named ``standard-N`` with dims only."""
    c = (n - 1) / 2.0
    d = np.asarray(STANDARD_VIEW["direction"], dtype=float)
    d /= np.linalg.norm(d)
    eye = [float(c + STANDARD_VIEW["distance_per_n"] * n * x) for x in d]
    return SceneConfig.model_validate({
        "name": f"standard-{n}",
        "description": "built-in standard oblique view of the whole volume",
        "camera": {"eye": eye, "look_at": [c, c, c], "up": [0.0, 0.0, 1.0],
                   "fov_deg": STANDARD_VIEW["fov_deg"], "projection": "perspective"},
        "volume": {"dims": [n, n, n]},
    }, strict=False)


@dataclass(frozen=True)
class SceneGeometry:
    """What timing needs of a scene: a camera and the volume's dimensions."""
    name: str
    camera: Camera
    dims: tuple[int, int, int]


def scene_dims(scene: SceneConfig, source: str = "(scene)",
               base_dir: Path | None = None) -> tuple[int, int, int]:
    """The scene volume's size (nx, ny, nz) as every timing tier reads it: ``volume.dims``,
    or ``volume.size`` of a synthetic volume, or a volume file's header (read and checked;
    ``base_dir``: where a relative path is read from).  ``dse validate`` calls this too.
    Raises InputError for a synthetic volume without a size or an unreadable header."""
    vol = scene.volume
    if vol.dims is not None:
        return tuple(vol.dims)
    if vol.synthetic is not None:
        return synthetic_dims(vol, source)
    from ..io.volume import resolve_volume_path
    from ..io.volume_header import volume_dims_from_header
    path = resolve_volume_path(vol.path, base_dir)       # also pyvista-examples:NAME
    return volume_dims_from_header(path, source)


def synthetic_dims(vol, source: str = "(scene)") -> tuple[int, int, int]:
    """(nx, ny, nz) of the generated volume of ``vol`` (a scene's ``volume`` section with
    ``synthetic``): its ``size``, one edge or three.  InputError when there is no size."""
    size = vol.size
    if size is None:
        raise InputError("is required with volume.synthetic (voxels per edge, or [nx, ny, nz])",
                         source=source, key="volume.size")
    return (size,) * 3 if isinstance(size, int) else tuple(size)


def check_volume_fits(dims, n: int, source: str = "(scene)") -> None:
    """Raise InputError when a scene volume of ``dims`` is larger than the machine's volume
    memory (n = ``volume.n``) along any axis (``source`` names the scene)."""
    if max(dims) > n:
        axis = "xyz"[int(np.argmax(dims))]
        raise InputError(f"the scene's volume is {dims[0]}x{dims[1]}x{dims[2]} voxels, larger "
                         f"than the machine's volume memory (volume.n = {n}) along {axis}",
                         source=source, key="volume", value=list(dims),
                         fix="use a machine with a larger volume.n or a smaller volume")


def scene_geometry(scene: SceneConfig, machine: MachineConfig, source: str = "(scene)",
                   base_dir: Path | None = None) -> SceneGeometry:
    """The :class:`SceneGeometry` of ``scene`` (its camera and volume size, a volume file's
    header read from ``base_dir``) for ``machine``; InputError when the volume does not fit
    the machine's volume memory or its size cannot be read."""
    dims = scene_dims(scene, source, base_dir)
    check_volume_fits(dims, machine.volume.n, source)
    return SceneGeometry(name=scene.name, camera=camera_from_config(scene.camera), dims=dims)


def resolve_geometry(cfg: MachineConfig, scene: SceneConfig | None, source: str = "(scene)",
                     base_dir: Path | None = None) -> SceneGeometry:
    """The geometry of ``scene`` for machine ``cfg``, or of the standard view of an n^3
    volume when ``scene`` is None.  ``base_dir``: where a relative volume path is read
    from (the scene file's folder); only a volume file's header is read."""
    if scene is None:
        scene, source = standard_scene(cfg.volume.n), "(standard view)"
    return scene_geometry(scene, cfg, source, base_dir)
