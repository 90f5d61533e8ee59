"""Dotted keys of the machine config: which exist, their kinds, and a helpful refusal.

Shared by every file type that names machine keys (sweeps, searches, calibrations),
with the two rules sweeps and searches share: derived keys, and the executor.
A key is dotted from the top of the machine file (``memory.cycle_ns``); a *leaf* is
a key that holds a value, not a section.
"""

from __future__ import annotations

import difflib
import typing
from typing import Any, Literal, Union

from .base import Node, Rule, _node_classes
from .machine import MachineConfig

__all__ = ["machine_leaf", "machine_leaves", "leaf_kind", "close_to", "unknown_key_rule",
           "check_derived", "check_executor"]


def machine_leaf(path: str) -> Any:
    """The type annotation of the machine config leaf at dotted ``path``
    (``memory.cycle_ns`` -> ``float``); None when ``path`` is not a leaf (unknown, or a
    section such as ``memory``)."""
    cls: type[Node] = MachineConfig
    parts = path.split(".")
    for depth, part in enumerate(parts):
        field = cls.model_fields.get(part)
        if field is None:
            return None
        nodes = _node_classes(field.annotation)
        if depth == len(parts) - 1:
            return None if nodes else field.annotation
        if not nodes:
            return None
        cls = nodes[0]
    return None


def machine_leaves() -> list[str]:
    """Every leaf key of the machine config, dotted (``memory.cycle_ns``, ...), in the
    order of the config's sections and fields."""
    out: list[str] = []

    def walk(cls: type[Node], prefix: str) -> None:
        for name, field in cls.model_fields.items():
            nodes = _node_classes(field.annotation)
            if nodes:
                walk(nodes[0], f"{prefix}{name}.")
            else:
                out.append(prefix + name)
    walk(MachineConfig, "")
    return out


def leaf_kind(annotation: Any) -> str:
    """'int', 'float', 'bool', 'str' or 'choice' (a Literal) for a leaf annotation
    (:func:`machine_leaf`); an Optional leaf has its inner kind; anything else 'other'."""
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    if typing.get_origin(annotation) is Literal:
        return "choice"
    if typing.get_origin(annotation) is Union and len(args) == 1:
        return leaf_kind(args[0])
    for kind, typ in (("bool", bool), ("int", int), ("float", float), ("str", str)):
        if annotation is typ:
            return kind
    return "other"


def close_to(name: str, names: list[str]) -> str:
    """A "; did you mean ...?" hint with up to three of ``names`` close to ``name``
    (empty when none is)."""
    close = difflib.get_close_matches(name, names, n=3, cutoff=0.6)
    return f"; did you mean {', '.join(close)}?" if close else ""


def unknown_key_rule(key: str, candidates: list[str] | None = None) -> str:
    """The rule for a ``key`` that is not a machine config leaf, with up to three close
    matches among ``candidates`` (default: every leaf) as a "did you mean" hint."""
    hint = close_to(key, candidates if candidates is not None else machine_leaves())
    return f"is not a machine config key{hint} (keys are dotted, e.g. memory.cycle_ns)"


def check_derived(derived: dict, moved: dict, what: str, verb: str) -> None:
    """Raise :class:`Rule` unless every key of ``derived`` is a machine leaf and none is
    also in ``moved`` (the file's axes or parameters: ``what`` names one of them, ``verb``
    says what the file does to it, e.g. "axis", "swept")."""
    for key in derived:
        if machine_leaf(key) is None:
            raise Rule(f"derived.{key}", None, unknown_key_rule(key))
        if key in moved:
            raise Rule(f"derived.{key}", None, f"is also {what}; a key is either {verb} or "
                       "derived, not both")


def check_executor(executor: str | None) -> None:
    """Raise :class:`Rule` unless ``executor`` is None, local, serial or a scheduler address."""
    if executor is not None and executor not in ("local", "serial") and "://" not in executor:
        raise Rule("executor", executor, "must be local, serial or a dask scheduler "
                   "address such as tcp://127.0.0.1:8786")
