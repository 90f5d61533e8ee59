"""``dse simulate``: frame timing of one machine on one scene."""

from __future__ import annotations

import json
import sys

from .common import add_model_args, load_model_and_scene


HELP = "frame time of a machine on a scene"
DESCRIPTION = ("Frame timing of one machine model on one scene. Times in the JSON are in seconds; "
               "the event model runs in integer picoseconds.")


def add_arguments(p) -> None:
    """The arguments of ``dse simulate`` on the parser ``p``."""
    from ..tiers.dispatch import FIDELITIES, TIERS
    add_model_args(p)
    p.add_argument("--fidelity", choices=list(FIDELITIES), default="event",
                   help="event: the discrete-event model (the reference); analytic: closed "
                        "form, exact when every ray costs the same in every unit; vector: "
                        "the model's exact recurrences over every ray; sampled: the event "
                        "model on a sample of the rays, with a 99%% interval; auto: the "
                        "cheapest tier exact for the model (default: event)")
    p.add_argument("--allow", metavar="TIER[,TIER...]", default=None,
                   help="with --fidelity auto: the tiers it may choose from "
                        f"(default: all of {', '.join(TIERS)})")
    p.add_argument("--seed", type=int, default=0,
                   help="seed of the sampled tier's draw (default: 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


#: An event-model run longer than this (wall seconds) gets a note on stderr that an
#: exact cheaper tier exists (the vector tier is exact for every configuration).
LONG_EVENT_RUN_S = 5.0


def _cheaper_tier_note(result) -> str | None:
    if result.fidelity != "event" or result.wall_s < LONG_EVENT_RUN_S:
        return None
    return (f"note: this event-model run took {result.wall_s:.1f} s. The vector tier is exact "
            "for every configuration (docs/tiers.md) and gives the same frame time, "
            "latency and bottleneck in milliseconds: --fidelity auto picks the cheapest "
            "exact tier. Keep --fidelity event for the FIFO occupancies and event counts.")


def run(args) -> int:
    """Time the model of ``args`` on its scene with :func:`dse.api.simulate` and print the
    result: ``result.to_json()`` with ``--json``, else a readable summary; a note on stderr
    when a long event run has an exact cheaper tier.  Exit status 0 (bad input, a part
    that cannot meet the machine included, raises InputError, which the CLI turns into
    status 2)."""
    from ..api import simulate
    from ..cost import machine_parts
    from ..errors import InputError
    cfg, scene, source, base = load_model_and_scene(args)
    # A part that cannot meet the machine is refused, naming both (docs/cost.md).
    machine_parts(cfg, (args.model + (" with --set" if args.overrides else ""))
                  if args.model else "(built-in defaults)")
    allow = None
    if args.allow is not None:
        allow = tuple(t.strip() for t in args.allow.split(",") if t.strip())
        if args.fidelity != "auto":
            raise InputError("only applies with --fidelity auto", source="--allow",
                             value=args.allow)
    if args.seed < 0:
        raise InputError("must be >= 0", source="--seed", value=args.seed)
    result = simulate(cfg, scene, fidelity=args.fidelity, source=source, base_dir=base,
                      allow=allow, seed=args.seed)
    note = _cheaper_tier_note(result)
    if note:
        print(note, file=sys.stderr)
    if args.json:
        print(json.dumps(result.to_json(), sort_keys=True))
    else:
        from ..report.text import fmt_time, timing_summary
        print(timing_summary(cfg, result))
        j = result.to_json()
        if "ci_s" in j:
            lo, hi = j["ci_s"]
            print(f"99% interval:        {fmt_time(lo)} ... {fmt_time(hi)}")
        elif j.get("error_bound_s") is not None:
            print(f"error bound:         {fmt_time(j['error_bound_s'])}")
        if result.frames > 1:
            print(f"frames:              {result.frames} (frame time is the steady-state "
                  f"period; the run ends at {fmt_time(j['run_s'])})")
    return 0
