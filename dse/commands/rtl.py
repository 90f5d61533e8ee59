"""``dse rtl``: the machine as register-transfer logic, simulated for one frame and held
against the event model and the emulator (docs/rtl.md)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .common import add_model_args


HELP = "build the machine as RTL (Amaranth), simulate a frame, check the model"
DESCRIPTION = ("Elaborate the machine's register-transfer twin for this config (n <= 32, screens up "
               "to 64x64) in the clock rtl.clock_ns (every unit time a whole number of clocks), "
               "write DIR/machine.v, simulate one frame a --scene on the one design (views loaded at "
               "run time), write DIR/frame.exr, DIR/frame.png (frame-K.* for later views) and "
               "DIR/rtl.json: the RTL's cycles and counters against those of dse simulate of the "
               "same config and scene (model_cycles, model_units, model_fifos), and the image "
               "against the machine emulator in the same fixed-point configuration; exit status "
               "1 when any of them differ, or when --synth's tools fail (rtl.json keeps the "
               "simulation and synth_error). Unset fixed-point keys get the twin's defaults "
               "(rdp.setup_bits 16, lut.output_bits 8, vcp.datapath_bits 8, lut.delta_d_levels 4). "
               "It builds the discrete and continuous models (single-ported or split banks), culling "
               "per pixel or by spans, in scanline order; what it does not build is refused with the "
               "key named (docs/rtl.md). Needs the extra: pip install -e '.[rtl]'.")


def add_arguments(p) -> None:
    """The arguments of ``dse rtl`` on the parser ``p``."""
    add_model_args(p, scenes=True)
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the results "
                   "(created if missing)")
    p.add_argument("--json", action="store_true", help="print rtl.json")
    p.add_argument("--synth", action="store_true",
                   help="also synthesise (yosys synth_ecp5: LUTs, FFs, BRAMs, DSPs per unit) "
                        "and place and route (nextpnr-ecp5: Fmax); minutes at n = 32")


def run(args) -> int:
    """``dse rtl``: refuse what the twin does not build, load the scene and its volume,
    run the twin (:func:`dse.rtl.run.run_twin`), print rtl.json or a summary; exit status
    0 when the twin's cycles, counters and image equal the model's and the emulator's, 1
    when any differ (each named on stderr), 2 for an input error (raised)."""
    from ..config import load_machine, load_scene, parse_overrides
    from ..errors import InputError
    from ..rtl import require_amaranth
    from ..rtl.params import check_size, check_supported
    overrides = parse_overrides(args.overrides)
    cfg = load_machine(args.model, overrides)
    check_size(cfg)                         # refused before anything is built
    require_amaranth()
    from ..io.volume import read_scene_volume
    from ..render.emulator import check_fits
    from ..rtl import SCENES_DIR
    from ..rtl.run import run_twin, twin_defaults
    paths = args.scene or [str(SCENES_DIR / "rtl-blobs.yaml")]
    scenes = [load_scene(sp) for sp in paths]
    for sp, scene in zip(paths, scenes):
        if scene.volume.synthetic is None and scene.volume.path is None:
            raise InputError("needs voxels (volume.synthetic or volume.path) for the twin",
                             source=sp, key="volume")
    cfg, applied = twin_defaults(cfg, {k for k, _ in overrides})
    views = []
    for sp, scene in zip(paths, scenes):
        check_supported(cfg, scene)
        base = Path(sp).resolve().parent
        volume = read_scene_volume(scene, sp, base)
        check_fits(volume.dims, cfg, sp)
        views.append((scene, volume, sp, base))
    out_dir = Path(args.out)
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError("must be a folder", source="--out", value=args.out)
    progress = None if args.json else (lambda m: print(f"dse rtl: {m}", file=sys.stderr))
    res = run_twin(cfg, *views[0], out_dir, synth=args.synth, applied=applied,
                   progress=progress, more_views=views[1:])
    if args.json:
        print(json.dumps(res, indent=2, sort_keys=True))
    else:
        print(f"cycles {res['cycles']}  model_cycles {res['model_cycles']:g}  "
              f"({'equal' if res['cycles_match'] else 'DIFFERENT'})  "
              f"counters {'equal' if res['units_equal'] and res['fifos_equal'] else 'DIFFERENT'}"
              f"  image_max_abs_diff {res['image_max_abs_diff']:g}  "
              f"rays {res['rays_dispatched']}  bottleneck {res['bottleneck_model']} (model), "
              f"{res['bottleneck_rtl']} (counters)")
        if "synth" in res:
            t = res["synth"]["total"]
            met = res["synth"].get("clock_met")
            clock = (f"rtl.clock_ns {res['clock_ns']:g} ({1000 / res['clock_ns']:g} MHz) "
                     + {True: "met", False: "NOT met", None: "not routed"}[met])
            print(f"synth: {t['luts']} LUTs, {t['ffs']} FFs, {t['brams']} BRAMs, "
                  f"{t['dsps']} DSPs; Fmax {res['synth'].get('fmax_mhz')} MHz; {clock}")
        print(f"start-up {res['fill_clocks']} clocks from start to the frame's clock 0, "
              "outside cycles and the model (the RDP's pipeline fill and, culling by "
              "spans, its pre-pass; docs/rtl.md)")
        for k, f in enumerate(res.get("frames", [])[1:], start=1):
            print(f"frame {k} ({f['scene']}): cycles {f['cycles']}  model_cycles "
                  f"{f['model_cycles']:g}  {'equal' if f['equal'] else 'DIFFERENT'}")
        print(f"wrote {out_dir}/{', '.join(res['files'])}")
    for d in res["differences"]:
        print(f"dse rtl: DIFFERENT: {d}", file=sys.stderr)
    if "synth_error" in res:
        print(f"dse rtl: synthesis failed: {res['synth_error']} (the simulation's results "
              f"are in {out_dir / 'rtl.json'})", file=sys.stderr)
        return 1
    return 0 if res["equal"] else 1
