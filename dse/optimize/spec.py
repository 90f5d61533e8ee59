"""From a search file to what the search needs: the design space, workloads, names checked.

The workloads, the base model, derived keys, parameter constraints and the
tier are resolved exactly as a sweep's (:mod:`dse.sweep.spec`), so a design
point of a search has the same identity (``config_hash``) as the same point
of a sweep: one store serves both, and no point is evaluated twice.  The
points are hashed with the evaluation seed 0, as in a sweep without a seed;
the search's ``seed`` steers the proposals only.

Constraints are split: one that reads only machine keys and scene variables
is checked before a point is evaluated (a point failing it is not run); one
that reads a result field is checked on the result.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from ..config.base import validate
from ..config.keys import close_to, leaf_kind, machine_leaf, machine_leaves
from ..config.load import read_yaml_file
from ..config.search import SearchConfig
from ..errors import InputError
from ..sweep.expr import Expr
from ..sweep.spec import SCENE_NAMES, SweepSpec, parse_expr, spec_identity, sweep_from_data
from .fields import IMAGE_FIELDS, TEXT_FIELDS, result_fields

__all__ = ["SearchSpec", "load_search", "search_from_data", "Objective"]


@dataclass(frozen=True)
class Objective:
    """One objective: a result field or machine key, and ``min`` or ``max``."""
    name: str
    sense: str           # min | max


@dataclass
class SearchSpec:
    """A loaded search: its validated ``config``; ``sweep``, the search as a sweep (the
    workloads, base model, derived keys and parameter constraints, resolved as a
    sweep's); the objectives; the result constraints with their index in the file;
    the file index of each parameter constraint; the machine's leaf keys; the search's
    ``identity`` (:func:`dse.sweep.spec.spec_identity`) and the outputs each point
    computes (``image_error`` too when a name needs an image)."""
    source: str
    config: SearchConfig
    sweep: SweepSpec                     # workloads, model, derived, parameter constraints
    objectives: tuple[Objective, ...]
    result_constraints: tuple[tuple[int, Expr], ...]   # (index in the file, expression)
    param_constraint_index: tuple[int, ...]            # file index of each sweep constraint
    leaves: frozenset
    identity: str
    outputs: tuple[str, ...]

    @property
    def workloads(self):
        """The search's workloads: the sweep's scene entries, in file order."""
        return self.sweep.scenes


@dataclass(frozen=True)
class _Names:
    """What an objective or a constraint may name: machine keys and result fields."""
    leaves: frozenset
    fields: list

    @property
    def known(self) -> list[str]:
        """Every name, machine keys first (for "did you mean" hints)."""
        return sorted(self.leaves) + self.fields


def _objectives(cfg: SearchConfig, names: _Names, source: str) -> list[Objective]:
    """The file's objectives, each a numeric result field or a machine key."""
    out = []
    for name, sense in cfg.objectives.items():
        if name not in names.leaves and name not in names.fields:
            raise InputError(f"is not a result field of dse simulate --json, psnr_db or a "
                             f"machine config key{close_to(name, names.known)}", source=source,
                             key=f"objectives.{name}", value=sense)
        if name in TEXT_FIELDS:
            raise InputError("is text (the limiting unit's name): an objective must be a "
                             "number; use it in a constraint, e.g. bottleneck != \"vcp\"",
                             source=source, key=f"objectives.{name}", value=sense)
        out.append(Objective(name, sense))
    return out


def _split_constraints(cfg: SearchConfig, names: _Names, source: str):
    """(parameter constraint texts, their file indices, result constraints): a constraint
    that reads a result field is checked on the result, any other before evaluating."""
    param_texts, param_index, result_cons = [], [], []
    for i, text in enumerate(cfg.constraints):
        expr = parse_expr(text, source, f"constraints[{i}]")
        unknown = [n for n in sorted(expr.names)
                   if n not in names.leaves and n not in names.fields and n not in SCENE_NAMES]
        if unknown:
            raise InputError(f"refers to {unknown[0]}, which is not a result field, psnr_db, "
                             f"a machine config key or a scene variable "
                             f"({', '.join(SCENE_NAMES)}){close_to(unknown[0], names.known)}",
                             source=source, key=f"constraints[{i}]", value=text)
        if any(n in names.fields for n in expr.names):
            result_cons.append((i, expr))
        else:
            param_texts.append(text)
            param_index.append(i)
    return param_texts, param_index, result_cons


def _check_standard_view(cfg: SearchConfig, source: str) -> None:
    """The standard view renders the whole n^3 volume: a search moving n would compare
    different workloads on one front (smaller volumes are cheaper and faster)."""
    if "standard" not in cfg.scenes:
        return
    moving = "parameters.volume.n" if "volume.n" in cfg.parameters else (
        "derived.volume.n" if isinstance(cfg.derived.get("volume.n"), str) else None)
    if moving:
        raise InputError("moves volume.n on the standard view, whose workload follows it "
                         "(it renders the whole n³ volume): one front would compare "
                         "different workloads", source=source, key=moving,
                         fix="fix volume.n (derived: {volume.n: 256}), or give scene "
                             "files, for which volume.n is the machine's capacity")


def _as_sweep(cfg: SearchConfig, param_texts: list, param_index: list, outputs: list,
              source: str, path: Optional[Path]) -> SweepSpec:
    """The search as a sweep (one sampled point; its axes the parameters), so its points
    are resolved and hashed as a sweep's.  Errors name the search file's keys."""
    axes = {}
    for key, p in cfg.parameters.items():
        if p.choices is not None:
            axes[key] = list(p.choices)
        else:
            axes[key] = {"from": p.low, "to": p.high, "scale": "log" if p.log else "linear"}
    sweep_data = {"schema_version": 1, "name": cfg.name, "model": cfg.model,
                  "scenes": list(cfg.scenes), "design": "random", "samples": 1, "seed": 0,
                  "axes": axes, "derived": dict(cfg.derived), "constraints": param_texts,
                  "fidelity": cfg.fidelity, "outputs": outputs}
    try:
        return sweep_from_data(sweep_data, source, path)
    except InputError as exc:
        key = exc.key
        if key.startswith("constraints["):
            k = int(key[len("constraints["):].split("]")[0])
            key = f"constraints[{param_index[k]}]" + key.split("]", 1)[1]
        elif key.startswith("axes."):
            key = "parameters." + key[len("axes."):]
        if key != exc.key:
            kwargs = {} if exc.value is InputError._MISSING else {"value": exc.value}
            raise InputError(exc.rule, source=exc.source, key=key, fix=exc.fix,
                             **kwargs) from None
        raise


def _check_choices(cfg: SearchConfig, source: str) -> None:
    """Every listed choice is a value of its key's type (a whole number for an int key)."""
    for key, p in cfg.parameters.items():
        kind = leaf_kind(machine_leaf(key))
        for j, c in enumerate(p.choices or ()):
            bad = (kind in ("int", "float") and (isinstance(c, bool) or
                                                 not isinstance(c, (int, float)))) \
                or (kind == "int" and isinstance(c, float) and not c.is_integer()) \
                or (kind == "bool" and not isinstance(c, bool))
            if bad:
                raise InputError(f"must be a {'whole number' if kind == 'int' else kind} "
                                 f"for {key}", source=source,
                                 key=f"parameters.{key}.choices[{j}]", value=c)


def _check_images(sweep: SweepSpec, objectives, result_cons, source: str) -> None:
    """An image field needs voxels to render in every workload."""
    for i, scene in enumerate(sweep.scenes):
        if scene.config is None or (scene.config.volume.path is None
                                    and scene.config.volume.synthetic is None):
            where = next((f"objectives.{o.name}" for o in objectives
                          if o.name in IMAGE_FIELDS), None) or \
                f"constraints[{next(i for i, e in result_cons if e.names & set(IMAGE_FIELDS))}]"
            raise InputError(f"needs an image of each workload, but scenes[{i}] = "
                             f"{scene.label} has no voxels to render (the standard view "
                             "is timing only)", source=source, key=where,
                             fix="give scene files with volume.path or volume.synthetic, "
                                 "e.g. models/scenes/sphere.yaml")


def search_from_data(data: Any, source: str, path: Optional[Path] = None) -> SearchSpec:
    """Validate parsed search data (``path``, the file, anchors relative paths) and resolve
    its model, workloads and names: a :class:`SearchSpec`, or an InputError naming the key."""
    cfg = validate(SearchConfig, data, source)
    from ..config.machine import MachineConfig
    from ..machine.timing import machine_timing
    names = _Names(frozenset(machine_leaves()),
                   result_fields(machine_timing(MachineConfig()).cost_dict))
    objectives = _objectives(cfg, names, source)
    param_texts, param_index, result_cons = _split_constraints(cfg, names, source)
    uses_image = any(o.name in IMAGE_FIELDS for o in objectives) or any(
        e.names & set(IMAGE_FIELDS) for _, e in result_cons)
    _check_standard_view(cfg, source)
    if cfg.screen is not None and uses_image:
        raise InputError(f"times designs only, but an objective or constraint needs an "
                         f"image ({', '.join(IMAGE_FIELDS)}): a screen cannot rank on it",
                         source=source, key="screen", value=cfg.screen,
                         fix="drop screen:, or the image field")
    outputs = ["timing", "image_error"] if uses_image else ["timing"]
    sweep = _as_sweep(cfg, param_texts, param_index, outputs, source, path)
    _check_choices(cfg, source)
    if uses_image:
        _check_images(sweep, objectives, result_cons, source)
    return SearchSpec(source=source, config=cfg, sweep=sweep, objectives=tuple(objectives),
                      result_constraints=tuple(result_cons),
                      param_constraint_index=tuple(param_index), leaves=names.leaves,
                      identity=spec_identity("search", cfg, sweep.base_data, sweep.scenes),
                      outputs=tuple(outputs))


def load_search(path: str | Path) -> SearchSpec:
    """Read and validate a search file (see :func:`search_from_data`)."""
    p = Path(path)
    return search_from_data(read_yaml_file(p), str(path), p)
