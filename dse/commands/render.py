"""``dse render``: the image a machine produces for a scene, and its error against a reference."""

from __future__ import annotations

import json
from pathlib import Path

from .common import add_model_args, load_model_and_scene


HELP = "render a scene as the machine would (and compare with a reference)"
DESCRIPTION = ("Render the scene's volume as the machine's datapath computes it (or with the float64 "
               "reference ray caster) and write it in the format of the output's extension (EXR "
               "float, PNG 8-bit, TIFF 16-bit; linear RGB). With --compare both are rendered, both "
               "images are written and the machine image's error against the reference is reported "
               "and written as an error map. --scene is required: the standard view has no voxels.")


def add_arguments(p) -> None:
    """The arguments of ``dse render`` on the parser ``p``."""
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


def _check_output(path: str | None, suffixes: tuple, flag: str) -> Path | None:
    """``path`` as a Path (None stays None); InputError, naming ``flag``, when its suffix is
    not one of ``suffixes`` or its folder does not exist (checked before any rendering)."""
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


def run(args) -> int:
    """``dse render``: check the outputs, load model, scene and volume, render and write
    (:mod:`dse.render.compare`), print the report; exit status 0."""
    import sys

    from ..errors import InputError
    from ..io.images import IMAGE_SUFFIXES
    from ..io.volume import read_scene_volume
    from ..render.compare import render_image, write_render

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
    res = render_image(cfg, scene, volume, source=source, renderer=args.renderer,
                       compare=args.compare)
    report = write_render(res, out, png=png, z_output=z_out)
    if args.json:
        print(json.dumps(report, sort_keys=True))
    else:
        print("\n".join(_summary(res, report, out)))
    return 0


def _summary(res, report: dict, out: Path) -> list[str]:
    """The lines ``dse render`` prints without --json: the frame, and with --compare the
    error and where the other frame and the error maps went."""
    image = res.image
    lines = [f"{image.renderer} image of {res.scene.name!r} on {res.cfg.name!r}: "
             f"{image.width}x{image.height}, {image.rays_dispatched:,} rays, "
             f"{image.samples:,} samples in {image.wall_s:.3f} s "
             f"({image.samples_per_s / 1e6:.1f} M samples/s) -> {out}"]
    err = res.error
    if err is None:
        return lines
    exr = out.suffix.lower() == ".exr"
    scale = report["error_scale"]
    psnr = "identical" if report["identical"] else f"{err.psnr_db:.2f} dB"
    lines.append(f"machine vs reference: PSNR {psnr}, RMS {err.rms:.3g}, max error "
                 f"{err.max_error:.3g} at {list(err.max_pixel)}, NaN pixels "
                 f"{err.nan_count}, FLIP {err.flip_mean:.4f}")
    other = res.other.renderer
    lines.append(f"{other} image -> {report[other + '_image']}")
    shown_maps = [p for p in (None if exr else report["error_image"],
                              report.get("error_png")) if p]
    lines.append(f"error map -> {report['error_image']}"
                 + (" (|machine - reference| per channel, unscaled)" if exr else ""))
    if shown_maps:
        lines.append(f"error map for viewing ({', '.join(shown_maps)}): the largest channel "
                     f"error scaled to its maximum {scale:.3g} (linear RGB), magma colours; "
                     f"colour bar on the right edge, 0 at the bottom to {scale:.3g} at the top")
    return lines
