"""``dse render``: the image a machine produces for a scene, and its error against a reference."""

from __future__ import annotations

import json
import math
from pathlib import Path

from .common import add_model_args, load_model_and_scene


def register(sub) -> None:
    p = sub.add_parser(
        "render", help="render a scene as the machine would (and compare with a reference)",
        description="Render the scene's volume as the machine's datapath computes it "
                    "(or with the float64 reference ray caster) and write it in the format of "
                    "the output's extension (EXR float, PNG 8-bit, TIFF 16-bit; linear RGB). "
                    "With --compare both are rendered, both images are written and the "
                    "machine image's error against the reference is reported and written as "
                    "an error map. --scene is required: the standard view has no voxels.")
    add_model_args(p)
    for action in p._actions:          # render has no default view: say so in --help
        if action.dest == "scene":
            action.help = ("scene YAML file with voxels (volume.path or volume.synthetic); "
                           "required: the standard view has a volume size but no voxels")
    p.add_argument("-o", "--output", required=True, metavar="OUT.exr",
                   help="the image to write; the format follows the extension: .exr (float32), "
                        ".png (8-bit), .tif/.tiff (16-bit), all linear RGB")
    p.add_argument("--png", metavar="OUT.png", help="also write an 8-bit PNG of the image "
                   "(and, with --compare, OUT-error.png of the error map)")
    p.add_argument("--renderer", choices=["machine", "reference"], default="machine",
                   help="which image OUT.exr holds (default: machine)")
    p.add_argument("--compare", action="store_true",
                   help="render both; write the other image as OUT-<other>.EXT and the error "
                        "map as OUT-error.EXT (EXR: |machine - reference| unscaled; PNG, "
                        "TIFF: scaled to its maximum, false colour, colour bar on the right) "
                        "and report RMS, PSNR, max error, NaNs, FLIP and the map's scale")
    p.add_argument("--z", metavar="OUT_Z.exr", dest="z_output",
                   help="also write the Z image (depth of the first non-transparent sample "
                        "along the ray; 0 where there is none)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _check_output(path: str | None, suffixes: tuple, flag: str) -> Path | None:
    from ..errors import InputError
    if path is None:
        return None
    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise InputError(f"must end in {' or '.join(suffixes)}", source=flag, value=path)
    folder = p.resolve().parent
    if not folder.is_dir():
        raise InputError("the output folder does not exist", source=flag, value=path)
    return p


def _finite(x):
    return x if isinstance(x, (int, float)) and math.isfinite(x) else None


def run(args) -> int:
    import numpy as np

    from ..errors import InputError
    import sys

    from ..io.images import (IMAGE_SUFFIXES, compare_images, error_display, error_map,
                             write_exr, write_image, write_png)
    from ..io.volume import read_scene_volume
    from ..render.emulator import MachineEmulator, check_fits
    from ..render.reference import render_reference

    out = _check_output(args.output, IMAGE_SUFFIXES, "-o")
    png = _check_output(args.png, (".png",), "--png")
    z_out = _check_output(args.z_output, (".exr",), "--z")
    cfg, scene, source, base = load_model_and_scene(args)
    if scene is None:
        raise InputError("is required: rendering needs a scene with voxels (volume.path or "
                         "volume.synthetic)", source="command line", key="--scene")
    volume = read_scene_volume(scene, source, base)
    if volume.info.get("note"):
        print(f"note: {volume.info['note']}", file=sys.stderr)
    check_fits(volume.dims, cfg, source)
    machine = image = reference = None
    # Each renderer runs once untimed on a sliver of the screen first, so that wall_s is
    # the frame's, not the loading of the compiled kernels.
    if args.renderer == "machine" or args.compare:
        emulator = MachineEmulator(cfg, scene, volume, source)
        emulator.warm_up()
        machine = emulator.render()
    if args.renderer == "reference" or args.compare:
        render_reference(scene, volume, 2, 2)
        reference = render_reference(scene, volume, cfg.screen.width, cfg.screen.height)
    image = machine if args.renderer == "machine" else reference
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
    if args.compare:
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
    if args.json:
        print(json.dumps(report, sort_keys=True))
    else:
        print(f"{image.renderer} image of {scene.name!r} on {cfg.name!r}: "
              f"{image.width}x{image.height}, {image.rays_dispatched:,} rays, "
              f"{image.samples:,} samples in {image.wall_s:.3f} s "
              f"({image.samples_per_s / 1e6:.1f} M samples/s) -> {out}")
        if args.compare:
            psnr = "identical" if report["identical"] else f"{err.psnr_db:.2f} dB"
            print(f"machine vs reference: PSNR {psnr}, RMS {err.rms:.3g}, max error "
                  f"{err.max_error:.3g} at {list(err.max_pixel)}, NaN pixels "
                  f"{err.nan_count}, FLIP {err.flip_mean:.4f}")
            print(f"{other.renderer} image -> {report[other.renderer + '_image']}")
            shown_maps = [p for p in (None if out.suffix.lower() == ".exr" else
                                      report["error_image"], report.get("error_png")) if p]
            print(f"error map -> {report['error_image']}"
                  + (" (|machine - reference| per channel, unscaled)"
                     if out.suffix.lower() == ".exr" else ""))
            if shown_maps:
                print(f"error map for viewing ({', '.join(shown_maps)}): the largest channel "
                      f"error scaled to its maximum {scale:.3g} (linear RGB), magma colours; "
                      f"colour bar on the right edge, 0 at the bottom to {scale:.3g} at the top")
    return 0
