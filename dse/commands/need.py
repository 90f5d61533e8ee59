"""``dse need``: what a machine needs to render a scene at a target frame rate."""

from __future__ import annotations

import json

from .common import add_model_args, load_model_and_scene


def register(sub) -> None:
    from ..inverse import DEFAULT_KNOBS, KNOBS
    p = sub.add_parser("need", help="what a machine needs for a target frame rate",
                       description="Solve the inverse question: for each knob on its own "
                                   "(the others held), the loosest value that renders the "
                                   "scene at --fps, timed by an exact tier. Example: "
                                   "dse need --fps 60 --set volume.n=512")
    p.add_argument("model", nargs="?", default=None,
                   help="machine model YAML file (default: the built-in paper machine)")
    add_model_args(p, model_required=False)
    p.add_argument("--fps", type=float, required=True, help="target frames per second")
    p.add_argument("--knob", action="append", default=None, metavar="KEY",
                   help=f"solve only this knob (repeatable; default: all of "
                        f"{', '.join(DEFAULT_KNOBS)}); known: {', '.join(KNOBS)}")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..inverse import DEFAULT_KNOBS, requirements
    cfg, scene, source, base = load_model_and_scene(args)
    rep = requirements(cfg, scene, fps=args.fps, knobs=tuple(args.knob or DEFAULT_KNOBS),
                       source=source, base_dir=base)
    if args.json:
        print(json.dumps(rep.to_json(), sort_keys=True))
        return 0
    print(f"target:        {rep.fps:g} frames/s = {rep.target_frame_s * 1e3:.4g} ms per frame")
    print(f"machine now:   {rep.frame_time_s * 1e3:.4g} ms ({1 / rep.frame_time_s:.4g} "
          f"frames/s), limited by {rep.bottleneck}: target {'met' if rep.met else 'missed'}")
    print(f"work:          {rep.rays_dispatched:,} rays, {rep.samples_per_frame * rep.fps:.4g} "
          f"samples/s at the target; volume memory {rep.memory_bytes / 2**20:,.6g} MiB")
    print("each knob on its own (the others as now):")
    for r in rep.requirements:
        need = "-" if r.needed is None else f"{r.needed:g}"
        print(f"  {r.key:22s} now {r.current:<10g} needs {need:<12s} "
              f"({r.frame_time_s * 1e3:.4g} ms, {r.bottleneck}; "
              f"{r.memory_bytes / 2**20:,.6g} MiB)  {r.note}")
    return 0
