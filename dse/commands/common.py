"""Arguments and loading shared by several commands."""

from __future__ import annotations

import argparse

__all__ = ["add_model_args", "load_model_and_scene", "print_warnings", "add_json_arg", "print_json",
           "format_value"]


def add_model_args(p: argparse.ArgumentParser, model_required: bool = True,
                   scenes: bool = False) -> None:
    """MODEL, --scene (repeatable with ``scenes``: a list) and repeatable --set KEY=VALUE."""
    if model_required:
        p.add_argument("model", help="machine model YAML file (e.g. models/akashi92.yaml)")
    if scenes:
        p.add_argument("--scene", action="append", default=None,
                       help="scene YAML file (repeatable: the views, rendered back to back)")
    else:
        p.add_argument("--scene",
                       help="scene YAML file (default: the standard view of an n^3 volume)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a model key, e.g. --set vcp.node_latency_ns=250 (repeatable)")


def load_model_and_scene(args):
    """(machine config, scene config or None, scene source name, scene folder or None)."""
    from ..config import load_machine, load_scene, parse_overrides
    cfg = load_machine(args.model, parse_overrides(args.overrides))
    print_warnings(cfg)
    scene = load_scene(args.scene) if args.scene else None
    from ..io.shipped import shipped_path
    base = shipped_path(args.scene).resolve().parent if args.scene else None
    return cfg, scene, (args.scene or "(standard view)"), base


def print_warnings(cfg, source: str = "") -> None:
    """Valid but strange input (dse.config.notes): one ``warning:`` line each on stderr."""
    import sys

    from ..config.notes import machine_warnings
    for w in machine_warnings(cfg, source):
        print(f"warning: {w}", file=sys.stderr)


def add_json_arg(p: argparse.ArgumentParser) -> None:
    """``--json``: the result as one JSON object on stdout (messages stay on stderr)."""
    p.add_argument("--json", action="store_true",
                   help="print the result as one JSON object on stdout")


def print_json(obj) -> None:
    """One JSON object on one line of stdout (paths and other objects as strings)."""
    import json

    def plain(o):
        """A NumPy scalar as its Python value; anything else JSON cannot hold as a string."""
        return o.item() if hasattr(o, "item") and not isinstance(o, (list, dict)) else str(o)
    print(json.dumps(obj, sort_keys=True, default=plain))


def format_value(v) -> str:
    """A parameter or objective value as a person reads it: booleans as written in
    YAML (true/false), floats to 6 significant digits."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)
