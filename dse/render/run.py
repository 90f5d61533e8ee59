"""``dse render`` as a library call: render a scene as the machine does (or with the
reference ray caster), write the image, and with ``compare`` render both and measure and
write the machine image's error against the reference.

Each renderer runs once untimed on a sliver of the screen first, so that a frame's
``wall_s`` is the frame's and not the loading of the compiled code.  The files go through
:mod:`dse.io.images` (atomic writes); the volume comes loaded (:func:`dse.io.volume.
read_scene_volume`), so nothing here reads a file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .image import RenderImage

__all__ = ["RenderRun", "run_render"]


@dataclass(frozen=True)
class RenderRun:
    """What :func:`run_render` rendered and wrote.

    image:      the frame written to the output file (the machine's or the reference's)
    machine, reference: the frames rendered (None for the one not asked for)
    error:      ``dse.io.images.ImageError`` of machine against reference (with compare)
    error_scale: the largest channel error, the top of the displayed error map's scale
    report:     the JSON object ``dse render --json`` prints (paths as strings)
    """
    image: RenderImage
    machine: RenderImage | None
    reference: RenderImage | None
    error: object | None = None
    error_scale: float | None = None
    report: dict = field(default_factory=dict)

    @property
    def other(self) -> RenderImage | None:
        """With compare, the frame not in the output file; None otherwise."""
        if self.error is None:
            return None
        return self.reference if self.image is self.machine else self.machine


def _finite(x):
    """``x`` when it is a finite number, else None (JSON has no inf or NaN)."""
    return x if isinstance(x, (int, float)) and math.isfinite(x) else None


def _render(cfg, scene, volume, source: str, renderer: str, compare: bool) -> tuple:
    """(machine, reference) frames, each warmed up first; None for one not asked for."""
    from .emulator import MachineEmulator
    from .reference import render_reference
    machine = reference = None
    if renderer == "machine" or compare:
        emulator = MachineEmulator(cfg, scene, volume, source)
        emulator.warm_up()
        machine = emulator.render()
    if renderer == "reference" or compare:
        render_reference(scene, volume, 2, 2)
        reference = render_reference(scene, volume, cfg.screen.width, cfg.screen.height)
    return machine, reference


def _write_comparison(machine: RenderImage, reference: RenderImage, image: RenderImage,
                      out: Path, png: Path | None, report: dict) -> tuple:
    """Write the other frame beside ``out`` and the error map (and its PNG); add their
    paths and the error's figures to ``report``.  Returns (ImageError, error scale)."""
    from ..io.images import compare_images, error_display, error_map, write_exr, write_image, \
        write_png
    other = reference if image is machine else machine
    other_path = out.with_name(f"{out.stem}-{other.renderer}{out.suffix}")
    err_path = out.with_name(f"{out.stem}-error{out.suffix}")
    write_image(other_path, other.rgb)
    errors = error_map(machine.rgb, reference.rgb)
    shown, scale = error_display(errors)
    if out.suffix.lower() == ".exr":
        write_exr(err_path, errors)         # the numbers, unscaled
    else:
        write_image(err_path, shown)        # for looking at: scaled, with a colour bar
    report["error_scale"] = scale
    if png is not None:
        err_png = png.with_name(f"{png.stem}-error.png")
        write_png(err_png, shown)
        report["error_png"] = str(err_png)
    err = compare_images(machine.rgb, reference.rgb)
    report.update({
        f"{other.renderer}_image": str(other_path), "error_image": str(err_path),
        "psnr_db": _finite(err.psnr_db), "identical": err.rms == 0.0,
        "rms": err.rms, "max_error": _finite(err.max_error),
        "max_pixel": list(err.max_pixel), "mean_error": err.mean_error,
        "nan_count": err.nan_count, "flip_mean": _finite(err.flip_mean),
        "machine_wall_s": machine.wall_s, "reference_wall_s": reference.wall_s,
        "reference_samples": reference.samples})
    return err, scale


def run_render(cfg, scene, volume, output, *, source: str = "(scene)",
               renderer: str = "machine", compare: bool = False, png=None,
               z_output=None) -> RenderRun:
    """Render ``scene`` (a SceneConfig with ``volume``'s voxels, a render.volumes.Volume) on
    machine ``cfg`` and write the frame to ``output`` in the format of its suffix (EXR,
    PNG, TIFF: :func:`dse.io.images.write_image`).

    ``renderer``: ``"machine"`` (the emulator) or ``"reference"``: the frame in
    ``output``.  ``png``: also an 8-bit PNG of it; ``z_output``: also its Z image as EXR
    (0 where no sample has opacity).  ``compare``: render both, write the other as
    OUT-<other>.EXT and the error map as OUT-error.EXT (EXR: |machine - reference|
    unscaled; PNG, TIFF: scaled to its maximum, false colour, colour bar) and, with
    ``png``, OUT-error.png.  Raises InputError when the volume or the screen does not fit
    (before anything is rendered) or a file cannot be written.  Returns a
    :class:`RenderRun`."""
    from ..io.images import write_exr, write_image, write_png
    from .emulator import check_fits

    out = Path(output)
    png = Path(png) if png is not None else None
    z_out = Path(z_output) if z_output is not None else None
    check_fits(volume.dims, cfg, source)
    machine, reference = _render(cfg, scene, volume, source, renderer, compare)
    image = machine if renderer == "machine" else reference
    write_image(out, image.rgb)
    if png is not None:
        write_png(png, image.rgb)
    if z_out is not None:
        write_exr(z_out, np.where(np.isfinite(image.z), image.z, 0.0))
    report = {
        "renderer": image.renderer, "image": str(out), "png": str(png) if png else None,
        "z_image": str(z_out) if z_out else None, "scene": scene.name, "model": cfg.name,
        "width": image.width, "height": image.height, "volume_dims": list(volume.dims),
        "rays_dispatched": image.rays_dispatched, "samples": image.samples,
        "wall_s": image.wall_s, "samples_per_s": image.samples_per_s,
    }
    if machine is not None:
        report.update({"machine_samples": machine.info["machine_samples"],
                       "interpolation": cfg.vmu.interpolation,
                       "delta_d_levels": cfg.lut.delta_d_levels,
                       "compositing": machine.info["compositing"]})
    if reference is not None:
        report["reference_step"] = reference.info["reference_step"]
    err = scale = None
    if compare:
        err, scale = _write_comparison(machine, reference, image, out, png, report)
    return RenderRun(image=image, machine=machine, reference=reference, error=err,
                     error_scale=scale, report=report)
