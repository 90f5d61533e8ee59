"""``dse need``: what a machine needs to render a scene at a target frame rate."""

from __future__ import annotations

import json

from .common import add_model_args, format_value, load_model_and_scene


def register(sub) -> None:
    from ..optimize.inverse import DEFAULT_KNOBS, KNOBS
    p = sub.add_parser("need", help="what a machine needs for a target frame rate",
                       description="Solve the inverse question: for each knob on its own "
                                   "(the others held), the loosest value that renders the "
                                   "scene at --fps, timed by an exact tier. With two or more "
                                   "--vary keys, a multi-objective search names the cheapest "
                                   "designs (in --cost) that meet --fps. Examples: "
                                   "dse need --fps 60 --set volume.n=512; dse need --fps 30 "
                                   "--vary memory.cycle_ns=20:200 --vary vmu.nodes=64,128,256 "
                                   "--cost cost.vcp_nodes --set volume.n=256")
    p.add_argument("model", nargs="?", default=None,
                   help="machine model YAML file (default: the built-in paper machine)")
    add_model_args(p, model_required=False)
    p.add_argument("--fps", type=float, required=True, help="target frames per second")
    p.add_argument("--knob", action="append", default=None, metavar="KEY",
                   help=f"solve only this knob (repeatable; default: all of "
                        f"{', '.join(DEFAULT_KNOBS)}); known: {', '.join(KNOBS)}")
    p.add_argument("--vary", action="append", default=[], metavar="KEY=LOW:HIGH|KEY=A,B,C",
                   help="let this key move (repeatable, at least two): a range or a list of "
                        "choices. Then a multi-objective search (docs/optimize.md) names the "
                        "cheapest designs that meet --fps, instead of one knob at a time")
    p.add_argument("--cost", default=None, metavar="FIELD",
                   help="with --vary: the cost to minimise, any field of dse simulate --json "
                        "or a config key (default: cost.vmu_nodes), e.g. cost.vcp_nodes, "
                        "memory_bytes")
    p.add_argument("--budget", type=int, default=None, metavar="N",
                   help="with --vary: designs to evaluate (default: 60)")
    p.add_argument("--seed", type=int, default=0, help="with --vary: the search's seed")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="with --vary: keep the search's store in DIR (resumable; default: a "
                        "temporary folder, removed)")
    p.add_argument("--jobs", type=int, default=None, metavar="K",
                   help="with --vary: local worker processes")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _run_search(args) -> int:
    from ..config import parse_overrides
    from ..errors import InputError
    from ..optimize.need import DEFAULT_BUDGET, DEFAULT_COST, SHOWN, need_by_search
    if args.knob:
        raise InputError("--knob solves one knob at a time; with --vary the search moves "
                         "every varied key at once: give one or the other", source="--knob",
                         value=args.knob)
    load_model_and_scene(args)          # the model and scene as they are must be valid
    rep = need_by_search(args.model, parse_overrides(args.overrides), args.scene,
                         fps=args.fps, vary=args.vary, cost=args.cost or DEFAULT_COST,
                         budget=args.budget or DEFAULT_BUDGET, seed=args.seed, out=args.out,
                         jobs=args.jobs, progress=not args.json)
    if args.json:
        print(json.dumps(rep.to_json(), sort_keys=True))
        return 0
    print(f"target:        {rep.fps:g} frames/s = {rep.target_frame_s * 1e3:.4g} ms per frame")
    print(f"searched:      {rep.evaluated} designs moving {', '.join(a.split('=')[0] for a in args.vary)}"
          f"; {len(rep.meeting)} meet the target")
    if not rep.meeting:
        print("no design evaluated meets the target: widen the ranges or raise --budget")
        return 0
    print(f"the cheapest in {rep.cost} that meet it:")
    for e in rep.meeting[:SHOWN]:
        pars = ", ".join(f"{k}={format_value(v)}" for k, v in e.parameters.items())
        print(f"  {rep.cost} {format_value(e.objectives[rep.cost])}: "
              f"{e.objectives['frame_time_s'] * 1e3:.4g} ms  ({pars})")
    if rep.out:
        print(f"  -> {rep.out}/front.json; dse report {rep.out}")
    return 0



def run(args) -> int:
    from ..optimize.inverse import DEFAULT_KNOBS, requirements
    if args.vary:
        return _run_search(args)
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
