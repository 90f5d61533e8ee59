"""``dse diff MODEL_A MODEL_B``: the same figures of two machine models side by side."""

from __future__ import annotations

from .common import add_json_arg, print_json


HELP = "compare two machine models on the same scenes"
DESCRIPTION = ("Simulate two machine models on the same scenes and print, per scene and field, A, B, "
               "the change B - A in the field's unit and relative to A.")


def add_arguments(p) -> None:
    """The arguments of ``dse diff`` on the parser ``p``."""
    from ..expect.run import DIFF_FIELDS
    from ..tiers.dispatch import FIDELITIES
    p.add_argument("model_a", metavar="MODEL_A", help="machine model YAML file")
    p.add_argument("model_b", metavar="MODEL_B", help="machine model YAML file")
    p.add_argument("--scene", action="append", default=None, metavar="FILE",
                   help="scene YAML file (repeatable; default: the standard view)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a key in both models (repeatable)")
    p.add_argument("--fidelity", default="auto",
                   choices=FIDELITIES,
                   help="tier (default: auto, the cheapest exact one)")
    p.add_argument("--field", dest="fields", action="append", default=None, metavar="FIELD",
                   help="a field of dse simulate --json, dotted into objects "
                        f"(repeatable; default: {', '.join(DIFF_FIELDS)})")
    add_json_arg(p)


def run(args) -> int:
    """Print the fields of the two models of ``args`` side by side; exit status 0."""
    from ..config import parse_overrides
    from ..expect.run import DIFF_FIELDS, diff_models
    from ..expect.table import rows_table
    rows = diff_models(args.model_a, args.model_b, args.scene or [None],
                       parse_overrides(args.overrides), args.fidelity,
                       args.fields or DIFF_FIELDS)
    if args.json:
        print_json({"model_a": args.model_a, "model_b": args.model_b,
                    "rows": [r.to_json() for r in rows]})
        return 0
    print(rows_table(rows, headers=("scene", "field", "A", "B"), tolerance=False))
    print(f"A = {args.model_a}, B = {args.model_b}; {sum(not r.ok for r in rows)} of "
          f"{len(rows)} fields differ")
    return 0
