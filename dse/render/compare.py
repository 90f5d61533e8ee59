"""The machine's image beside a reference rendering: what ``dse render`` does, as two
library calls.

:func:`render_image` renders a scene as the machine does (the emulator) or with the
float64 reference ray caster, or both, and measures the machine image's error against the
reference; :func:`write_render` writes the frames and error maps of such a result and
gives the JSON report of ``dse render --json``.  Each renderer runs once untimed on a
sliver of the screen first, so that a frame's ``wall_s`` is the frame's and not the
loading of the compiled code.  Files are read and written through :mod:`dse.io`
(``read_scene_volume``; the images atomically).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .image import RenderImage

__all__ = ["RenderResult", "render_image", "write_render", "RENDERERS"]

#: What ``renderer`` may name: the frame a result's ``image`` holds.
RENDERERS = ("machine", "reference")


@dataclass(frozen=True)
class RenderResult:
    """What :func:`render_image` rendered.

    cfg, scene, volume: the machine, the scene and its voxels (``volume.info`` holds any
    note from reading the file)
    image:      the frame asked for (``renderer``): the machine's or the reference's
    machine, reference: the frames rendered (None for one not asked for)
    error:      ``dse.io.images.ImageError`` of machine against reference (with compare:
                RMS, PSNR, max error and its pixel, NaN count, FLIP), else None
    """
    cfg: object
    scene: object
    volume: object
    image: RenderImage
    machine: RenderImage | None
    reference: RenderImage | None
    error: object | None = None

    @property
    def other(self) -> RenderImage | None:
        """With compare, the frame that is not ``image``; None otherwise."""
        if self.error is None:
            return None
        return self.reference if self.image is self.machine else self.machine

    def to_json(self) -> dict:
        """The result as JSON-safe figures (frame size, rays, samples, wall times; with
        compare the error, inf and NaN as None): ``dse render --json`` without the paths
        of its files."""
        cfg, image, machine, reference = self.cfg, self.image, self.machine, self.reference
        out = {
            "renderer": image.renderer, "scene": self.scene.name, "model": cfg.name,
            "width": image.width, "height": image.height,
            "volume_dims": list(self.volume.dims), "rays_dispatched": image.rays_dispatched,
            "samples": image.samples, "wall_s": image.wall_s,
            "samples_per_s": image.samples_per_s,
        }
        if machine is not None:
            out.update({"machine_samples": machine.info["machine_samples"],
                        "interpolation": cfg.vmu.interpolation,
                        "delta_d_levels": cfg.lut.delta_d_levels,
                        "compositing": machine.info["compositing"]})
        if reference is not None:
            out["reference_step"] = reference.info["reference_step"]
        err = self.error
        if err is not None:
            out.update({
                "psnr_db": _finite(err.psnr_db), "identical": err.rms == 0.0,
                "rms": err.rms, "max_error": _finite(err.max_error),
                "max_pixel": list(err.max_pixel), "mean_error": err.mean_error,
                "nan_count": err.nan_count, "flip_mean": _finite(err.flip_mean),
                "machine_wall_s": machine.wall_s, "reference_wall_s": reference.wall_s,
                "reference_samples": reference.samples})
        return out


def _finite(x):
    """``x`` when it is a finite number, else None (JSON has no inf or NaN)."""
    return x if isinstance(x, (int, float)) and math.isfinite(x) else None


def render_image(cfg, scene, volume=None, *, source: str = "(scene)", base_dir=None,
                 renderer: str = "machine", compare: bool = False) -> RenderResult:
    """Render ``scene`` (a SceneConfig with voxels: ``volume.path`` or ``volume.synthetic``)
    on machine ``cfg`` (a MachineConfig) and return a :class:`RenderResult`.

    ``volume``: the scene's voxels (a ``dse.render.volumes.Volume``), read from the scene
    (``base_dir``: the folder a relative ``volume.path`` is read from) when None.
    ``renderer``: ``"machine"`` (the emulator) or ``"reference"``, the frame of the result's
    ``image``; ``compare``: render both and measure machine against reference.  ``source``
    names the scene in messages.  Raises InputError when the scene has no voxels, or the
    volume or the screen does not fit (before anything is rendered)."""
    from ..io.images import compare_images
    from .emulator import MachineEmulator, check_fits
    from .reference import render_reference

    if renderer not in RENDERERS:
        raise ValueError(f"renderer must be one of {', '.join(RENDERERS)}, not {renderer!r}")
    if volume is None:
        from ..io.volume import read_scene_volume
        volume = read_scene_volume(scene, source, base_dir)
    check_fits(volume.dims, cfg, source)
    machine = reference = None
    if renderer == "machine" or compare:
        emulator = MachineEmulator(cfg, scene, volume, source)
        emulator.warm_up()
        machine = emulator.render()
    if renderer == "reference" or compare:
        render_reference(scene, volume, 2, 2)
        reference = render_reference(scene, volume, cfg.screen.width, cfg.screen.height)
    err = compare_images(machine.rgb, reference.rgb) if compare else None
    return RenderResult(cfg=cfg, scene=scene, volume=volume,
                        image=machine if renderer == "machine" else reference,
                        machine=machine, reference=reference, error=err)


def write_render(result: RenderResult, output, *, png=None, z_output=None) -> dict:
    """Write ``result``'s frame to ``output`` in the format of its suffix (.exr float32,
    .png 8-bit, .tif/.tiff 16-bit; linear RGB), ``png``: also an 8-bit PNG of it,
    ``z_output``: also its Z image as EXR (0 where no sample has opacity).  With a
    comparison, also the other frame as OUT-<other>.EXT and the error map as OUT-error.EXT
    (EXR: |machine - reference| per channel, unscaled; PNG, TIFF: the largest channel's
    error scaled to its maximum, false colour, colour bar on the right) and, with ``png``,
    OUT-error.png.  Returns ``result.to_json()`` with the files' paths (and, compared, the
    error map's scale ``error_scale``): the object ``dse render --json`` prints.  Raises
    InputError when a file cannot be written."""
    from ..io.images import error_display, error_map, write_exr, write_image, write_png

    out = Path(output)
    png = Path(png) if png is not None else None
    z_out = Path(z_output) if z_output is not None else None
    image = result.image
    write_image(out, image.rgb)
    if png is not None:
        write_png(png, image.rgb)
    if z_out is not None:
        write_exr(z_out, np.where(np.isfinite(image.z), image.z, 0.0))
    report = result.to_json()
    report.update({"image": str(out), "png": str(png) if png else None,
                   "z_image": str(z_out) if z_out else None})
    other = result.other
    if other is None:
        return report
    other_path = out.with_name(f"{out.stem}-{other.renderer}{out.suffix}")
    err_path = out.with_name(f"{out.stem}-error{out.suffix}")
    write_image(other_path, other.rgb)
    errors = error_map(result.machine.rgb, result.reference.rgb)
    shown, scale = error_display(errors)
    if out.suffix.lower() == ".exr":
        write_exr(err_path, errors)         # the numbers, unscaled
    else:
        write_image(err_path, shown)        # for looking at: scaled, with a colour bar
    report.update({f"{other.renderer}_image": str(other_path), "error_image": str(err_path),
                   "error_scale": scale})
    if png is not None:
        err_png = png.with_name(f"{png.stem}-error.png")
        write_png(err_png, shown)
        report["error_png"] = str(err_png)
    return report
