"""``dse simulate``: frame timing of one machine on one scene."""

from __future__ import annotations

import json

from .common import add_model_args, load_model_and_scene


def register(sub) -> None:
    from ..api import FIDELITIES
    p = sub.add_parser("simulate", help="frame time of a machine on a scene",
                       description="Frame timing of one machine model on one scene. Times in "
                                   "the JSON are in seconds; the event model runs in integer "
                                   "picoseconds.")
    add_model_args(p)
    p.add_argument("--fidelity", choices=list(FIDELITIES), default="event",
                   help="event: the discrete-event model (the reference); analytic: closed "
                        "form, exact when every ray costs the same in every unit "
                        "(default: event)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..api import simulate
    cfg, scene, source, base = load_model_and_scene(args)
    result = simulate(cfg, scene, fidelity=args.fidelity, source=source, base_dir=base)
    if args.json:
        print(json.dumps(result.to_json(), sort_keys=True))
    else:
        from ..report.text import timing_summary
        print(timing_summary(cfg, result))
    return 0
