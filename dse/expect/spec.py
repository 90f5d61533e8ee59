"""An expectations file: machine models, scenes, and the result fields to pin with tolerances.

YAML (or JSON, which is YAML)::

    model: ../models/akashi92.yaml      # default model, relative to this file (omit: defaults)
    fidelity: auto                      # default tier of every case (omit: auto)
    tolerances:                         # per field; a field without one must match exactly
      frame_time_s: {rel: 1.0e-9}
      latency_s: {abs: 1.0e-12}
    cases:
      paper-full-screen:
        set: {rdp.culling: false}       # --set overrides (dotted keys)
        scene: ../models/scenes/axis-front.yaml   # omit: the standard view
        expect: {frame_time_s: 0.026215255, bottleneck: pvm}

A field is a key of ``dse simulate --json``'s object, or a dotted path into it
(``units.pvm.interval_s``, ``utilization.vcp``).  A case may also give its own
``model``, ``fidelity``, ``seed`` and ``tolerances`` (merged over the file's).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from ..errors import InputError
from ..tiers.dispatch import check_fidelity

__all__ = ["Tolerance", "Case", "Expectations", "load_expectations", "expectations_from_data"]

_TOP = {"schema_version", "name", "description", "model", "fidelity", "seed", "tolerances",
        "cases"}
_CASE = {"description", "model", "scene", "set", "fidelity", "seed", "tolerances", "expect"}


@dataclass(frozen=True)
class Tolerance:
    """Allowed |actual - expected|: the larger of ``abs`` and ``rel`` x |expected|."""
    abs: float = 0.0
    rel: float = 0.0

    def allowed(self, expected: float) -> float:
        """The allowed |actual - expected| for ``expected``."""
        return max(self.abs, self.rel * abs(expected))


@dataclass(frozen=True)
class Case:
    """One case of an expectations file, resolved: its model and scene paths,
    overrides, tier, seed, the pinned fields and their tolerances."""
    name: str
    model: Optional[Path]            # None: the built-in defaults
    scene: Optional[Path]            # None: the standard view
    overrides: tuple                 # ((dotted key, value), ...)
    fidelity: str
    seed: int
    expect: dict                     # field -> expected value (in file order)
    tolerances: dict                 # field -> Tolerance


@dataclass
class Expectations:
    """A loaded expectations file: its path, the name used in messages, the
    parsed data (rewritten by ``--update``) and its cases in file order."""
    path: Path
    source: str
    data: dict                       # the parsed file, rewritten by --update
    cases: list = field(default_factory=list)


def _need_mapping(value: Any, source: str, key: str) -> dict:
    """``value`` when it is a mapping; else an InputError at ``key``."""
    if not isinstance(value, dict):
        raise InputError("must be a mapping", source=source, key=key, value=value)
    return value


def _unknown(d: dict, allowed: set, source: str, prefix: str) -> None:
    """InputError at the first key of ``d`` not in ``allowed`` (naming those)."""
    for k in d:
        if k not in allowed:
            raise InputError(f"unknown key (allowed: {', '.join(sorted(allowed))})",
                             source=source, key=f"{prefix}{k}", value=d[k])


def _tolerances(d: Any, source: str, key: str) -> dict:
    """A ``tolerances`` mapping as {field: Tolerance}; each entry gives ``abs``
    and/or ``rel``, numbers >= 0."""
    out = {}
    for fname, tol in _need_mapping(d, source, key).items():
        k = f"{key}.{fname}"
        tol = _need_mapping(tol, source, k)
        if not tol or set(tol) - {"abs", "rel"}:
            raise InputError("must give abs and/or rel (and nothing else)", source=source,
                             key=k, value=tol, fix="e.g. {rel: 1.0e-6} or {abs: 1.0e-9}")
        vals = {}
        for kind, v in tol.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0:
                raise InputError("must be a number >= 0", source=source, key=f"{k}.{kind}",
                                 value=v)
            vals[kind] = float(v)
        out[str(fname)] = Tolerance(**vals)
    return out


def _path(value: Any, base: Path, source: str, key: str) -> Optional[Path]:
    """A path written in the file, relative to ``base`` (the file's folder), or
    the shipped copy of a ``models/...`` path; None when not given."""
    if value is None:
        return None
    if not isinstance(value, str) or not value:
        raise InputError("must be a file path", source=source, key=key, value=value)
    from ..io.shipped import shipped_path
    p = Path(value)
    if p.is_absolute():
        return p
    if not (base / p).exists() and shipped_path(p).exists():
        return shipped_path(p)          # models/... from an installed wheel
    return base / p


def _seed(value: Any, source: str, key: str) -> int:
    """``value`` when it is an integer >= 0; else an InputError at ``key``."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise InputError("must be an integer >= 0", source=source, key=key, value=value)
    return value


def expectations_from_data(data: Any, source: str, path: Path) -> Expectations:
    """Validate parsed ``data`` (named ``source`` in messages) read from ``path`` into
    :class:`Expectations`; relative paths are taken from ``path``'s folder, and each
    case inherits the file's model, tier, seed and tolerances unless it gives its own.
    Raises InputError at the first problem, naming its key."""
    base = path.resolve().parent
    top = _need_mapping(data, source, "")
    _unknown(top, _TOP, source, "")
    if top.get("schema_version", 1) != 1:
        raise InputError("must be 1", source=source, key="schema_version",
                         value=top["schema_version"])
    model = _path(top.get("model"), base, source, "model")
    fid = check_fidelity(top.get("fidelity", "auto"), source, "fidelity")
    seed = _seed(top.get("seed", 0), source, "seed")
    tols = _tolerances(top.get("tolerances") or {}, source, "tolerances")
    cases = _need_mapping(top.get("cases"), source, "cases")
    if not cases:
        raise InputError("must list at least one case", source=source, key="cases")
    out = Expectations(path=path, source=source, data=top)
    for name, c in cases.items():
        pre = f"cases.{name}"
        c = _need_mapping(c, source, pre)
        _unknown(c, _CASE, source, pre + ".")
        expect = _need_mapping(c.get("expect"), source, pre + ".expect")
        if not expect:
            raise InputError("must pin at least one field", source=source, key=pre + ".expect")
        for fname, v in expect.items():
            if not isinstance(v, (int, float, str, bool)):
                raise InputError("must be a number, a string or a boolean", source=source,
                                 key=f"{pre}.expect.{fname}", value=v)
        over = _need_mapping(c.get("set") or {}, source, pre + ".set")
        out.cases.append(Case(
            name=str(name),
            model=_path(c["model"], base, source, pre + ".model") if "model" in c else model,
            scene=_path(c.get("scene"), base, source, pre + ".scene"),
            overrides=tuple((str(k), v) for k, v in over.items()),
            fidelity=check_fidelity(c.get("fidelity", fid), source, pre + ".fidelity"),
            seed=_seed(c.get("seed", seed), source, pre + ".seed"),
            expect={str(k): v for k, v in expect.items()},
            tolerances={**tols, **_tolerances(c.get("tolerances") or {}, source,
                                              pre + ".tolerances")}))
    return out


def load_expectations(path: str | Path) -> Expectations:
    """Read and validate an expectations file (YAML, or JSON by its ``.json`` suffix: JSON
    is read as JSON, so that ``1e-09`` is a number as JSON says)."""
    from ..config.load import read_yaml_file
    from ..io.shipped import shipped_path
    p = shipped_path(path)
    if p.suffix.lower() != ".json":
        return expectations_from_data(read_yaml_file(p), str(path), p)
    import json
    if not p.is_file():
        raise InputError("file not found", source=str(path))
    try:
        data = json.loads(p.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", source=str(path)) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON: {exc.msg} at line {exc.lineno}, column "
                         f"{exc.colno}", source=str(path)) from None
    return expectations_from_data(data, str(path), p)
