"""``dse need``: what a machine needs to render a scene at a target frame rate.

One knob at a time (``--knob``, the default) is :mod:`dse.optimize.need_bisect`;
several knobs moved together (``--vary``) are :mod:`dse.optimize.need_search`.
"""

from __future__ import annotations

from .common import add_model_args, format_value, load_model_and_scene, print_json


HELP = "what a machine needs for a target frame rate"
DESCRIPTION = ("Solve the inverse question: for each knob on its own (the others held), the loosest "
               "value that renders the scene at --fps, timed by an exact tier. With two or more "
               "--vary keys, a multi-objective search names the cheapest designs (in --cost) that "
               "meet --fps. Examples: dse need --fps 60 --set volume.n=512; dse need --fps 30 --vary "
               "memory.cycle_ns=20:200 --vary vmu.nodes=64,128,256 --cost cost.vcp_nodes --set "
               "volume.n=256")


def add_arguments(p) -> None:
    """The arguments of ``dse need`` on the parser ``p``."""
    from ..optimize.need_bisect import DEFAULT_KNOBS, KNOBS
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


def _by_search(args):
    """The several-knobs answer (``--vary``): a :class:`dse.optimize.need_search.NeedSearch`."""
    from ..config import parse_overrides
    from ..errors import InputError
    from ..optimize.need_search import DEFAULT_BUDGET, DEFAULT_COST, need_by_search
    if args.knob:
        raise InputError("--knob solves one knob at a time; with --vary the search moves "
                         "every varied key at once: give one or the other", source="--knob",
                         value=args.knob)
    load_model_and_scene(args)          # the model and scene as they are must be valid
    return need_by_search(args.model, parse_overrides(args.overrides), args.scene,
                          fps=args.fps, vary=args.vary, cost=args.cost or DEFAULT_COST,
                          budget=args.budget or DEFAULT_BUDGET, seed=args.seed, out=args.out,
                          jobs=args.jobs, progress=not args.json)


def _search_lines(rep, args) -> list[str]:
    """What the search evaluated and the cheapest designs that meet the target."""
    from ..optimize.need_search import SHOWN
    moving = ", ".join(a.split("=")[0] for a in args.vary)
    lines = [f"searched:      {rep.evaluated} designs moving {moving}; {len(rep.meeting)} "
             "meet the target"]
    if not rep.meeting:
        return lines + ["no design evaluated meets the target: widen the ranges or raise "
                        "--budget"]
    lines.append(f"the cheapest in {rep.cost} that meet it:")
    for e in rep.meeting[:SHOWN]:
        pars = ", ".join(f"{k}={format_value(v)}" for k, v in e.parameters.items())
        lines.append(f"  {rep.cost} {format_value(e.objectives[rep.cost])}: "
                     f"{e.objectives['frame_time_s'] * 1e3:.4g} ms  ({pars})")
    if rep.out:
        lines.append(f"  -> {rep.out}/front.json; dse report {rep.out}")
    return lines


def _by_bisection(args):
    """The one-knob-at-a-time answer: a :class:`dse.optimize.need_bisect.NeedReport`."""
    from ..optimize.need_bisect import DEFAULT_KNOBS, requirements
    cfg, scene, source, base = load_model_and_scene(args)
    return requirements(cfg, scene, fps=args.fps, knobs=tuple(args.knob or DEFAULT_KNOBS),
                        source=source, base_dir=base)


def _bisection_lines(rep) -> list[str]:
    """The machine as it is, its work, and each knob's requirement."""
    lines = [f"machine now:   {rep.frame_time_s * 1e3:.4g} ms ({1 / rep.frame_time_s:.4g} "
             f"frames/s), limited by {rep.bottleneck}: target {'met' if rep.met else 'missed'}",
             f"work:          {rep.rays_dispatched:,} rays, "
             f"{rep.samples_per_frame * rep.fps:.4g} samples/s at the target; volume memory "
             f"{rep.memory_bytes / 2**20:,.6g} MiB",
             "each knob on its own (the others as now):"]
    for r in rep.requirements:
        need = "-" if r.needed is None else f"{r.needed:g}"
        lines.append(f"  {r.key:22s} now {r.current:<10g} needs {need:<12s} "
                     f"({r.frame_time_s * 1e3:.4g} ms, {r.bottleneck}; "
                     f"{r.memory_bytes / 2**20:,.6g} MiB)  {r.note}")
    return lines


def run(args) -> int:
    """Answer ``dse need`` for ``args`` (by search with ``--vary``, else knob by
    knob) and print it; exit status 0."""
    rep = _by_search(args) if args.vary else _by_bisection(args)
    if args.json:
        print_json(rep.to_json())
        return 0
    print(f"target:        {rep.fps:g} frames/s = {rep.target_frame_s * 1e3:.4g} ms per frame")
    for line in _search_lines(rep, args) if args.vary else _bisection_lines(rep):
        print(line)
    return 0
