"""From a sweep file to validated points: scenes, derived values, constraints, hashes.

Every candidate point is (scene s, design point d), numbered
``point_index = s * D + d`` for D design points: scenes outermost, the
design's order inside.  For each candidate, in order:

1. the axis values are set;
2. ``derived`` expressions are evaluated in file order (each sees the axes
   and the derived keys before it) and set;
3. ``constraints`` are evaluated; a point for which any is false is dropped
   (its index is left unused);
4. the values are applied to the base model as overrides and the result is
   validated into a :class:`MachineConfig`, and the scene is checked against
   it; any problem stops the sweep with an InputError naming the point.

Names in expressions are machine config keys (looked up in the point, then
the base model, then the built-in defaults) and ``scene.nx``, ``scene.ny``,
``scene.nz``, ``scene.name`` (the scene's volume dimensions and name).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Optional

from ..config.base import dump, validate
from ..config.load import load_scene, machine_from_dict, read_yaml_file
from ..config.machine import MachineConfig
from ..config.keys import leaf_kind, machine_leaf, machine_leaves, unknown_key_rule
from ..config.scene import PYVISTA_EXAMPLES_PREFIX, SceneConfig
from ..config.sweep import MAX_POINTS, SweepConfig
from ..errors import InputError
from .design import Axis, build_axes, design_points, design_size
from .expr import Expr, ExprError
from .identity import canonical_json, point_hash, point_seed, sha256_hex

__all__ = ["SweepSpec", "SceneEntry", "PlannedPoint", "load_sweep", "sweep_from_data",
           "plan_points", "resolve_point", "check_sweep_data", "spec_identity", "parse_expr",
           "STANDARD", "SCENE_NAMES"]

#: The word that names the built-in standard view in ``scenes``.
STANDARD = "standard"
#: Scene variables an expression may read.
SCENE_NAMES = ("scene.nx", "scene.ny", "scene.nz", "scene.name")
#: Tiers that take a ray stream built in memory (so its size limit applies).
_COUNT_ONLY_TIERS = ("analytic",)


@dataclass(frozen=True)
class SceneEntry:
    """One scene of a sweep, resolved once (everything a worker needs to rebuild geometry)."""
    index: int
    label: str                       # as written in the sweep file ("standard" for the built-in)
    name: str                        # the scene's own name
    config: Optional[SceneConfig]    # None: the standard view of an n^3 volume
    source: str
    base_dir: Optional[str]          # folder of the scene file (relative volume paths)
    scene_json: str                  # canonical payload hashed into every point
    key: str                         # sha256 of scene_json (geometry cache key)
    dims: Optional[tuple[int, int, int]]   # None for the standard view (n^3)

    def volume_dims(self, n):
        """The scene's volume dimensions on a machine of size ``n`` (n^3 for the standard
        view)."""
        return self.dims if self.dims is not None else (n, n, n)


@dataclass(frozen=True)
class PlannedPoint:
    """A validated point, ready to run: its index, hash, scene, seed (from the hash,
    :func:`dse.sweep.identity.point_seed`), resolved config JSON and swept values."""
    index: int
    config_hash: str
    scene_index: int
    seed: int
    config_json: str
    values: dict                     # axis and derived values, by dotted key


@dataclass
class SweepSpec:
    """A loaded sweep: its config, base model, scenes and parsed expressions."""
    source: str
    path: Optional[Path]
    config: SweepConfig
    base_data: dict
    base_source: str
    scenes: tuple[SceneEntry, ...]
    axes: list[Axis]
    derived: list[tuple[str, str, Expr]]        # (key, kind, expression or constant)
    constraints: list[Expr]
    fidelity: str
    outputs: tuple[str, ...]
    seed: int
    identity: str
    base_flat: dict
    default_flat: dict

    @property
    def design_points(self) -> int:
        """How many points the design gives (before scenes and constraints)."""
        return design_size(self.config, self.axes)

    @property
    def candidates(self) -> int:
        """Design points times scenes (before constraints)."""
        return self.design_points * len(self.scenes)

    @property
    def value_keys(self) -> list[str]:
        """Axis keys then derived keys: the per-point value columns."""
        return [a.key for a in self.axes] + [k for k, _, _ in self.derived]


def _flatten(data: Any, prefix: str = "") -> dict:
    """A nested mapping as ``{dotted key: leaf value}``."""
    out = {}
    if isinstance(data, dict):
        for k, v in data.items():
            key = f"{prefix}{k}"
            if isinstance(v, dict):
                out.update(_flatten(v, key + "."))
            else:
                out[key] = v
    return out


def _scene_entry(index: int, label: str, sweep_dir: Path, source: str) -> SceneEntry:
    """The :class:`SceneEntry` of the ``index``-th scene, ``label`` as written in the
    sweep file (``standard``, or a path relative to ``sweep_dir``).  Its payload
    holds the resolved scene and, for a volume file, its path relative to the
    sweep (portable across machines), never the voxels."""
    from ..geometry.camera import camera_from_config
    from ..geometry.view import STANDARD_VIEW, scene_dims
    if label == STANDARD:
        payload = {"builtin": STANDARD, "view": STANDARD_VIEW}
        text = canonical_json(payload)
        return SceneEntry(index, label, STANDARD, None, "(standard view)", None, text,
                          sha256_hex(text), None)
    path = Path(label)
    if not path.is_absolute():
        path = sweep_dir / path
    try:
        scene = load_scene(path)
    except InputError as exc:
        if exc.rule == "file not found":
            raise InputError("scene file not found", source=source, key=f"scenes[{index}]",
                             value=label, fix=f"looked for {path}; paths are relative to the "
                             "sweep file, and 'standard' names the built-in view") from None
        raise
    base_dir = path.resolve().parent
    payload = dump(scene)
    if scene.volume.path is not None and not scene.volume.path.startswith(PYVISTA_EXAMPLES_PREFIX):
        # Where the volume file is, relative to the sweep (portable across machines).
        vol = Path(scene.volume.path)
        vol = vol if vol.is_absolute() else base_dir / vol
        payload["volume_file"] = _relative(vol, sweep_dir)
    # The volume's size is read (from its header for a file) and the camera checked once
    # per scene; each point then checks the size against its own n.
    dims = tuple(scene_dims(scene, str(path), base_dir))
    camera_from_config(scene.camera)
    text = canonical_json(payload)
    return SceneEntry(index, label, scene.name, scene, str(path), str(base_dir), text,
                      sha256_hex(text), dims)


def _relative(path: Path, start: Path) -> str:
    """``path`` relative to ``start`` as POSIX text (absolute on another drive)."""
    import os
    try:
        return Path(os.path.relpath(path.resolve(), start.resolve())).as_posix()
    except ValueError:   # another drive (Windows): keep it absolute
        return path.resolve().as_posix()


def parse_expr(text: str, source: str, key: str) -> Expr:
    """``text`` as an :class:`Expr`; a syntax error is an InputError at ``key``."""
    try:
        return Expr(text)
    except ExprError as exc:
        raise InputError(str(exc), source=source, key=key, value=text) from None


def _check_names(expr: Expr, source: str, key: str, later_derived: set[str]) -> None:
    """Every name ``expr`` reads is a machine leaf or a scene variable, and none is
    derived at or after ``key`` (``later_derived``)."""
    leaves = set(machine_leaves())
    for name in sorted(expr.names):
        if name in later_derived:
            raise InputError(f"refers to {name}, which is derived at or after this key; derived "
                             "values are evaluated in file order", source=source, key=key,
                             value=expr.text, fix="move it after the key it uses")
        if name not in leaves and name not in SCENE_NAMES:
            raise InputError(f"refers to {name}, which {unknown_key_rule(name)}; scene "
                             f"variables: {', '.join(SCENE_NAMES)}", source=source, key=key,
                             value=expr.text)


def _base_model(cfg: SweepConfig, sweep_dir: Path, source: str) -> tuple[dict, str]:
    """(the base model's data, where it came from): the file's ``model`` relative to the
    sweep's folder, or the built-in defaults."""
    if cfg.model is None:
        return {}, "(built-in defaults)"
    mpath = Path(cfg.model)
    mpath = mpath if mpath.is_absolute() else sweep_dir / mpath
    try:
        data = read_yaml_file(mpath)
    except InputError as exc:
        if exc.rule == "file not found":
            raise InputError("model file not found", source=source, key="model",
                             value=cfg.model, fix=f"looked for {mpath}; the path is "
                             "relative to the sweep file") from None
        raise
    if not isinstance(data, dict):
        raise InputError("the top level must be a mapping of keys to values",
                         source=str(mpath), value=data)
    from ..config.load import anchor_parts
    return anchor_parts(data, mpath.resolve().parent), str(mpath)


def _derived(cfg: SweepConfig, source: str) -> list[tuple[str, str, Any]]:
    """(key, kind, expression or constant) per derived key, in file order; each expression
    may read the axes and the derived keys before it."""
    out = []
    keys = list(cfg.derived)
    for pos, (key, value) in enumerate(cfg.derived.items()):
        kind = leaf_kind(machine_leaf(key))
        # A string is an expression, except a plain word for a string-valued key
        # (``vmu.interpolation: continuous``), which is that value.
        if isinstance(value, str) and (kind not in ("str", "choice") or _looks_like_expr(value)):
            expr = parse_expr(value, source, f"derived.{key}")
            _check_names(expr, source, f"derived.{key}", set(keys[pos:]))
            out.append((key, kind, expr))
        else:
            out.append((key, kind, value))
    return out


def _constraints(cfg: SweepConfig, source: str) -> list[Expr]:
    """The constraints, parsed, every name in them checked."""
    out = []
    for i, text in enumerate(cfg.constraints):
        expr = parse_expr(text, source, f"constraints[{i}]")
        _check_names(expr, source, f"constraints[{i}]", set())
        out.append(expr)
    return out


def sweep_from_data(data: Any, source: str, path: Optional[Path] = None) -> SweepSpec:
    """Validate parsed sweep data into a :class:`SweepSpec` (its points are checked by
    :func:`plan_points`); ``path``, the file, anchors relative paths (default: the current
    folder).  Raises :class:`InputError` naming ``source`` and the key."""
    cfg = validate(SweepConfig, data, source)
    sweep_dir = path.resolve().parent if path is not None else Path.cwd()
    from ..tiers.dispatch import check_fidelity
    check_fidelity(cfg.fidelity, source, key="fidelity")
    base_data, base_source = _base_model(cfg, sweep_dir, source)
    axes = build_axes(cfg)
    swept = {a.key for a in axes} | set(cfg.derived)
    # A problem in the base model itself, on a key no point changes, is the model's fault.
    try:
        machine_from_dict(base_data, base_source)
    except InputError as exc:
        if not any(exc.key == k or exc.key.startswith(k + ".") for k in swept):
            raise
    labels = cfg.scenes or [STANDARD]
    scenes = tuple(_scene_entry(i, lab, sweep_dir, source) for i, lab in enumerate(labels))
    derived, constraints = _derived(cfg, source), _constraints(cfg, source)
    candidates = design_size(cfg, axes) * len(scenes)
    if candidates > MAX_POINTS:
        raise InputError(f"gives {candidates:,} candidate points, more than the limit of "
                         f"{MAX_POINTS:,}", source=source, key="axes",
                         fix="use fewer values, or a sampled design (lhs, sobol, random)")
    return SweepSpec(source=source, path=path, config=cfg, base_data=base_data,
                     base_source=base_source, scenes=scenes, axes=axes, derived=derived,
                     constraints=constraints, fidelity=cfg.fidelity, outputs=tuple(cfg.outputs),
                     seed=cfg.seed if cfg.seed is not None else 0,
                     identity=spec_identity("sweep", cfg, base_data, scenes),
                     base_flat=_flatten(base_data), default_flat=_flatten(dump(MachineConfig())))


def _looks_like_expr(text: str) -> bool:
    """For a string-valued key: a plain word is a value, anything else an expression."""
    return not text.replace("_", "").replace("-", "").isalnum()


def spec_identity(kind: str, cfg, base_data: dict, scenes: tuple[SceneEntry, ...]) -> str:
    """The identity (SHA-256 hex) of a sweep or search: what decides its points and results.

    ``kind`` (``sweep`` or ``search``) names the file's config node ``cfg``, hashed
    without its name, description, executor and paths; the base model's data and the
    scenes' canonical payloads (not their paths) stand in for ``model`` and ``scenes``.
    """
    spec = dump(cfg)
    for k in ("name", "description", "executor", "model", "scenes"):
        spec.pop(k, None)
    return sha256_hex(canonical_json({kind: spec, "model": base_data,
                                      "scenes": [s.scene_json for s in scenes]}))


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file (its points are checked by :func:`plan_points`)."""
    from ..io.shipped import shipped_path
    p = shipped_path(path)
    return sweep_from_data(read_yaml_file(p), str(path), p)


class _Env:
    """Name lookup for one point: its values, then the base model, defaults, the scene."""
    __slots__ = ("values", "spec", "scene_vars")

    def __init__(self, values: dict, spec: SweepSpec, scene_vars: dict) -> None:
        self.values, self.spec, self.scene_vars = values, spec, scene_vars

    def __getitem__(self, name: str) -> Any:
        """The value of ``name``; KeyError when no table has it."""
        for table in (self.values, self.spec.base_flat, self.spec.default_flat,
                      self.scene_vars):
            if name in table:
                return table[name]
        raise KeyError(name)


def _scene_vars(scene: SceneEntry, n: Any) -> dict:
    """The scene variables of a point: the volume's dimensions (n^3 for the
    standard view) and the scene's name."""
    dims = scene.volume_dims(n)
    return {"scene.nx": dims[0], "scene.ny": dims[1], "scene.nz": dims[2],
            "scene.name": scene.name}


def _describe(values: dict, scene: SceneEntry) -> str:
    """A point's values and scene as ``key=value, ..., scene=LABEL`` (for messages)."""
    parts = [f"{k}={v!r}" for k, v in values.items()]
    parts.append(f"scene={scene.label}")
    return ", ".join(parts)


def _coerce(value: Any, kind: str) -> Any:
    """A derived number as its key wants it (an integral float for an int key is an int)."""
    if kind == "int" and isinstance(value, float) and value.is_integer():
        return int(value)
    if kind == "float" and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def resolve_point(spec: SweepSpec, index: int, values: dict,
                  scene: SceneEntry) -> Optional[PlannedPoint]:
    """Validate the candidate ``index`` of ``spec`` (``values``: its axis values by key)
    on ``scene``: derived values, constraints, the machine and the scene's fit.

    Returns the :class:`PlannedPoint` (its config hashed with the sweep's fidelity,
    outputs and seed), or None when a constraint drops it.  A bad point raises
    InputError naming the point's index, its values and the key.
    """
    where = f"{spec.source}: point {index}"
    env_values = dict(values)
    n = env_values.get("volume.n", spec.base_flat.get("volume.n",
                                                     spec.default_flat["volume.n"]))
    env = _Env(env_values, spec, _scene_vars(scene, n))
    for key, kind, expr in spec.derived:
        if isinstance(expr, Expr):
            try:
                value = expr.evaluate(env)
            except ExprError as exc:
                raise InputError(str(exc), source=where, key=f"derived.{key}", value=expr.text,
                                 fix=f"point {index} is {_describe(env_values, scene)}") from None
        else:
            value = expr
        env_values[key] = _coerce(value, kind)
        if key == "volume.n":
            env.scene_vars = _scene_vars(scene, env_values[key])
    for i, expr in enumerate(spec.constraints):
        try:
            keep = expr.evaluate(env)
        except ExprError as exc:
            raise InputError(str(exc), source=where, key=f"constraints[{i}]", value=expr.text,
                             fix=f"point {index} is {_describe(env_values, scene)}") from None
        if not isinstance(keep, bool):
            raise InputError(f"must give true or false, gave {keep!r}", source=where,
                             key=f"constraints[{i}]", value=expr.text)
        if not keep:
            return None
    _anchor_part_values(spec, env_values)
    try:
        cfg = machine_from_dict(spec.base_data, spec.base_source, env_values.items())
        _check_scene(spec, cfg, scene)
        _read_parts(cfg)
    except InputError as exc:
        kwargs = {} if exc.value is InputError._MISSING else {"value": exc.value}
        raise InputError(exc.rule, source=where, key=exc.key, **kwargs,
                         fix=f"point {index} is {_describe(env_values, scene)}") from None
    config_json = canonical_json(dump(cfg))
    h = point_hash(config_json, scene.scene_json, spec.fidelity, spec.outputs, spec.seed)
    return PlannedPoint(index=index, config_hash=h, scene_index=scene.index,
                        seed=point_seed(h), config_json=config_json, values=env_values)


def _anchor_part_values(spec: SweepSpec, values: dict) -> None:
    """A part path a point takes from the sweep file (``memory.part``, ``logic.part``)
    made absolute against the sweep file's folder, in place."""
    from ..config.part import PART_KEYS, anchor_part_ref
    keys = [k for k in PART_KEYS if k in values]
    if not keys:                 # most sweeps swap no part: no path resolved a point
        return
    base = spec.path.resolve().parent if spec.path is not None else Path.cwd()
    for key in keys:
        values[key] = anchor_part_ref(values[key], base)


def _read_parts(cfg: MachineConfig) -> None:
    """The part files the point names exist and are valid (an InputError otherwise);
    whether a part fits the point is the point's own question (``infeasible`` when not)."""
    from ..config.part import PART_KEYS, load_part
    for key in PART_KEYS:
        section, leaf = key.split(".")
        ref = getattr(getattr(cfg, section), leaf)
        if ref is not None:
            load_part(ref, key=key)


def _check_scene(spec: SweepSpec, cfg: MachineConfig, scene: SceneEntry) -> None:
    """The scene fits the machine, and a ray stream of the screen can be built if needed."""
    if scene.dims is not None:
        from ..geometry.view import check_volume_fits
        check_volume_fits(scene.dims, cfg.volume.n, scene.source)
    if spec.fidelity not in _COUNT_ONLY_TIERS:
        from ..machine.dispatch import MAX_SCREEN_PIXELS
        w, h = cfg.screen.width, cfg.screen.height
        if w * h > MAX_SCREEN_PIXELS:
            raise InputError(f"a {w}x{h} screen has {w * h:,} pixels, more than the "
                             f"{MAX_SCREEN_PIXELS:,} whose ray stream the {spec.fidelity} tier "
                             "can hold", key="screen.width", value=w,
                             fix="use fidelity: analytic, or a smaller screen")


def plan_points(spec: SweepSpec) -> Iterator[PlannedPoint]:
    """Every kept point of the sweep, validated, in index order (a generator)."""
    keys = [a.key for a in spec.axes]
    d_count = spec.design_points
    for scene in spec.scenes:
        base = scene.index * d_count
        for d, row in enumerate(design_points(spec.config, spec.axes)):
            point = resolve_point(spec, base + d, dict(zip(keys, row)), scene)
            if point is not None:
                yield point


def check_sweep_data(data: Any, source: str, path: Optional[Path] = None) -> int:
    """Validate parsed sweep ``data`` and every one of its points (as ``dse validate``
    does); returns the number of kept points, raises InputError at the first bad one."""
    spec = sweep_from_data(data, source, path)
    return sum(1 for _ in plan_points(spec))
