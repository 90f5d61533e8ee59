"""Reading config files and applying ``--set`` overrides (the I/O edge of config).

A file is read in bytes (at most :data:`MAX_CONFIG_BYTES`), decoded as UTF-8 and
parsed by :func:`dse.config.yamlsafe.parse_yaml`; an override ``KEY=VALUE`` is a
dotted key and a YAML scalar, applied to the file's data before validation, so a
bad override is reported like a bad key in the file (with ``--set`` as its source).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Iterable

from ..errors import InputError
from .base import validate
from .machine import MachineConfig
from .scene import SceneConfig
from .yamlsafe import parse_yaml

__all__ = ["read_yaml_file", "parse_overrides", "apply_overrides", "load_machine",
           "load_scene", "machine_from_dict", "detect_kind", "anchor_parts"]


#: The largest config file read (bytes): a larger one, or an endless one such as a device
#: (``model: /dev/zero``), is refused after reading this much rather than filling memory.
MAX_CONFIG_BYTES = 16 << 20


def read_yaml_file(path: str | Path) -> Any:
    """Read and parse one YAML file; a missing, unreadable or oversized file is an InputError.

    A missing ``models/...`` or ``sweeps/...`` path is read from the shipped copy
    (:func:`dse.io.shipped.shipped_path`)."""
    from ..io.shipped import shipped_path
    p = shipped_path(path)
    src = str(path)
    if not p.exists():
        raise InputError("file not found", source=src)
    if p.is_dir():
        raise InputError("is a directory, not a file", source=src)
    try:
        with open(p, "rb") as fh:
            raw = fh.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise InputError(f"cannot read file: {exc.strerror}", source=src) from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise InputError(f"is larger than {MAX_CONFIG_BYTES:,} bytes: not a config file",
                         source=src)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", source=src) from None
    return parse_yaml(text, src)


def parse_overrides(items: Iterable[str]) -> list[tuple[str, Any]]:
    """``["a.b=1", ...]`` -> ``[("a.b", 1), ...]``; values are parsed as YAML scalars
    (``true`` a bool, ``50`` an int, ``x`` a string, ``null`` None).  A malformed item
    (no ``=``, no dotted key, no value) is an InputError with source ``--set``; whether
    the key exists is checked when the overrides are applied and validated."""
    out = []
    for item in items:
        if "=" not in item:
            raise InputError("must be KEY=VALUE, e.g. vcp.node_latency_ns=250",
                             source="--set", value=item)
        key, _, text = item.partition("=")
        key = key.strip()
        if not key or any(not part for part in key.split(".")):
            raise InputError("the key must be a dotted path such as memory.cycle_ns",
                             source="--set", value=item)
        try:
            value = parse_yaml(text, "--set") if text.strip() else None
        except InputError as exc:
            raise InputError(exc.rule, source="--set", key=key, value=text) from None
        if value is None and text.strip() not in ("null", "~"):
            raise InputError("needs a value", source="--set", key=key, value=text)
        out.append((key, value))
    return out


def apply_overrides(data: dict, overrides: Iterable[tuple[str, Any]]) -> dict:
    """A deep copy of ``data`` (None: an empty mapping) with each dotted key set to its
    value, creating sections as needed; unknown keys are caught by validation.  Setting
    a key below a value that is not a mapping is an InputError."""
    data = copy.deepcopy(data) if data is not None else {}
    for key, value in overrides:
        node = data
        parts = key.split(".")
        for depth, part in enumerate(parts[:-1]):
            nxt = node.get(part) if isinstance(node, dict) else None
            if nxt is None:
                nxt = {}
                node[part] = nxt
            elif not isinstance(nxt, dict):
                raise InputError(f"{'.'.join(parts[:depth + 1])} is not a mapping, so it has no "
                                 f"key {parts[depth + 1]!r}", source="--set", key=key, value=value)
            node = nxt
        node[parts[-1]] = value
    return data


def machine_from_dict(data: Any, source: str,
                      overrides: Iterable[tuple[str, Any]] = ()) -> MachineConfig:
    """Validate plain ``data`` from ``source`` with ``overrides`` applied into a
    :class:`MachineConfig`.  An error caused by an override names ``SOURCE with --set``
    and the override's value."""
    overrides = list(overrides)
    if not isinstance(data, dict):
        raise InputError("the top level must be a mapping of keys to values", source=source,
                         value=data)
    merged = apply_overrides(data, overrides)
    try:
        return validate(MachineConfig, merged, source)
    except InputError as exc:
        # When the bad key came from --set, say so.
        for key, value in overrides:
            if exc.key and (exc.key == key or exc.key.startswith(key + ".")
                            or key.startswith(exc.key + ".") and exc.rule == "unknown key"):
                raise InputError(exc.rule, source=f"{source} with --set", key=exc.key,
                                 value=value, fix=exc.fix) from None
        raise


def load_machine(path: str | Path | None, overrides: Iterable[tuple[str, Any]] = ()) -> MachineConfig:
    """Load the machine model file at ``path`` (the built-in defaults, the paper's machine,
    when ``path`` is None) with ``overrides`` (``(dotted key, value)`` pairs, as from
    :func:`parse_overrides`) applied; a part path the file names (``memory.part``,
    ``logic.part``) is made absolute against the file's folder (whether the part fits is
    :func:`dse.cost.machine_parts`'s question).  Raises InputError for a bad file or key."""
    if path is None:
        return machine_from_dict({}, "(built-in defaults)", overrides)
    # An empty file is a mistake, not a request for the defaults.
    from ..io.shipped import shipped_path
    data = anchor_parts(read_yaml_file(path), shipped_path(path).resolve().parent)
    return machine_from_dict(data, str(path), overrides)


def anchor_parts(data: Any, base_dir: Path) -> Any:
    """Machine ``data`` with each part path it names (``memory.part``, ``logic.part``)
    made absolute against ``base_dir``, the folder of the file that wrote it (a part's
    name and an absolute path stay as they are); other data unchanged."""
    from .part import PART_KEYS, anchor_part_ref
    if not isinstance(data, dict):
        return data
    out = dict(data)
    for key in PART_KEYS:
        section, leaf = key.split(".")
        node = out.get(section)
        if isinstance(node, dict) and leaf in node:
            out[section] = {**node, leaf: anchor_part_ref(node[leaf], base_dir)}
    return out


def load_scene(path: str | Path) -> SceneConfig:
    """Load the scene file at ``path`` as a :class:`SceneConfig`.  A relative volume path
    stays as written: it is relative to the scene file's folder, which the caller passes
    on (``base_dir``) to whatever reads the volume."""
    return validate(SceneConfig, read_yaml_file(path), str(path))


def detect_kind(data: Any) -> str:
    """What a config file is, from its parsed ``data``'s top-level keys: ``scene``
    (``camera``), ``sweep`` (``axes`` or ``design``), ``search`` (``objectives``, for
    ``dse optimize``), ``calibration`` (``observations`` or ``parameters``),
    ``expectations`` (``cases``, for ``dse check``), ``part`` (``kind`` and ``sources``,
    a part file), else ``machine``; ``unknown`` when the data is not a mapping."""
    if not isinstance(data, dict):
        return "unknown"
    keys = set(data)
    if "camera" in keys:
        return "scene"
    if "axes" in keys or "design" in keys:
        return "sweep"
    if "objectives" in keys:
        return "search"
    if "observations" in keys or "parameters" in keys:
        return "calibration"
    if "cases" in keys:
        return "expectations"          # dse check (docs/check.md)
    if "sources" in keys and "kind" in keys:
        return "part"                  # models/parts/ (docs/cost.md)
    return "machine"
