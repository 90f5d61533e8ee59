"""Typed, frozen config nodes and the translation of validation errors.

Every config file becomes a tree of :class:`Node` objects: pydantic models
that forbid unknown keys, refuse NaN/Inf, never coerce between types
(``"100"`` is not a number, ``1`` is not ``true``) and are frozen once built.
:func:`validate` turns pydantic's errors into one :class:`InputError` that
names the file, the key path, the value and the rule (and, for an unknown
key, the keys that are allowed there)::

    models/m.yaml: vcp.node_latncy_ns = 5: unknown key (allowed keys here: arity, ...)

A validator that relates several keys raises :class:`Rule` with the key it blames;
the message then names that key under the node's path.
"""

from __future__ import annotations

import json
from typing import Any, TypeVar, get_args, get_origin
import types
import typing

from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import InputError

__all__ = ["Node", "Rule", "validate", "allowed_keys", "dump"]


class Rule(ValueError):
    """Raised by a cross-field validator: the key (dotted, relative to the node that
    raises it; "" for the node itself), the offending value (None: not shown) and the
    rule as a phrase ("must be <= volume.n = 64").  :func:`validate` turns it into an
    InputError whose key is the node's path joined with ``key``."""

    def __init__(self, key: str, value: Any, rule: str) -> None:
        super().__init__(rule)
        self.key = key
        self.value = value
        self.rule = rule

T = TypeVar("T", bound="Node")


class Node(BaseModel):
    """Base of every config node: strict, frozen, closed to unknown keys.

    Strict: no coercion between types (a string is never a number, 1 is never true);
    NaN and infinities are refused; defaults are validated too.  Frozen: a built node
    cannot change, so one machine can be shared by every point that uses it.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True,
                              allow_inf_nan=False, validate_default=True)


def _node_classes(annotation: Any) -> list[type[Node]]:
    """Node subclasses reachable from a field annotation (through Optional, unions, lists)."""
    out: list[type[Node]] = []
    if isinstance(annotation, type) and issubclass(annotation, Node):
        return [annotation]
    origin = get_origin(annotation)
    if origin in (typing.Union, types.UnionType, typing.Annotated) or origin is not None:
        for arg in get_args(annotation):
            out.extend(_node_classes(arg))
    return out


def allowed_keys(model: type[Node], loc: tuple) -> list[str] | None:
    """The keys allowed in the mapping at ``loc`` inside ``model`` (None if unknown)."""
    classes: list[type[Node]] = [model]
    for part in loc:
        if isinstance(part, int):
            continue
        nxt: list[type[Node]] = []
        for cls in classes:
            field = cls.model_fields.get(part)
            if field is None:
                continue
            nxt.extend(_node_classes(field.annotation))
        if not nxt:
            return None
        classes = nxt
    keys: set[str] = set()
    for cls in classes:
        keys.update(f.alias or name for name, f in cls.model_fields.items())
    return sorted(keys)


def _loc_to_path(loc: tuple) -> str:
    """A pydantic error location as the dotted key a user writes (``vcp.arity``,
    ``observations[2].set``), pydantic's pseudo-locations for unions left out."""
    path = ""
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        elif str(part).startswith(("function-", "tagged-union", "literal[", "list[", "tuple[")):
            continue
        else:
            path = f"{path}.{part}" if path else str(part)
    return path


def _clean_loc(loc: tuple) -> tuple:
    """``loc`` without the pseudo-locations pydantic inserts for unions ("int", "list[...]")."""
    skip_prefixes = ("function-", "tagged-union", "literal[", "list[", "tuple[", "constrained-")
    out = []
    for part in loc:
        if isinstance(part, str) and (part.startswith(skip_prefixes) or part in (
                "int", "float", "str", "bool", "none", "dict")):
            continue
        out.append(part)
    return tuple(out)


_RULES = {
    "int_type": "must be an integer",
    "float_type": "must be a number",
    "bool_type": "must be true or false",
    "string_type": "must be a string",
    "list_type": "must be a list",
    "tuple_type": "must be a list",
    "dict_type": "must be a mapping",
    "model_type": "must be a mapping",
    "model_attributes_type": "must be a mapping",
    "finite_number": "must be a finite number",
    "missing": "is required",
    "int_from_float": "must be an integer",
}


def _rule(err: dict) -> str:
    """One pydantic error as the rule a user reads: "must be > 0", "must be one of ...";
    a validator's own message as it is."""
    kind = err.get("type", "")
    if kind in _RULES:
        return _RULES[kind]
    ctx = err.get("ctx") or {}
    if kind == "greater_than":
        return f"must be > {ctx.get('gt')}"
    if kind == "greater_than_equal":
        return f"must be >= {ctx.get('ge')}"
    if kind == "less_than":
        return f"must be < {ctx.get('lt')}"
    if kind == "less_than_equal":
        return f"must be <= {ctx.get('le')}"
    if kind in ("literal_error", "enum"):
        return f"must be one of {ctx.get('expected')}"
    if kind in ("too_short", "too_long"):
        return err.get("msg", "has the wrong length").replace("List", "list").replace("Tuple", "list")
    if kind == "value_error":
        msg = str(err.get("msg", ""))
        return msg.removeprefix("Value error, ")
    if kind == "assertion_error":
        return str(err.get("msg", "")).removeprefix("Assertion failed, ")
    return str(err.get("msg", "is not valid"))


def validate(model: type[T], data: Any, source: str) -> T:
    """Build ``model`` from plain ``data`` (parsed YAML) read from ``source``.

    Any problem raises one :class:`InputError` naming ``source``, the key path, the value
    and the rule: an unknown key first (with the keys allowed there), then a missing one,
    then the first other problem (with the number of further problems).  Data that is
    not a mapping at the top, or cannot be represented as JSON, is refused the same way.
    """
    if not isinstance(data, dict):
        raise InputError(
            "the top level must be a mapping of keys to values",
            source=source, value=data if data is not None else "(empty document)")
    try:
        # Validate in JSON mode: YAML gives JSON-like data, and strict JSON mode
        # accepts a list for a tuple and an int for a float but never a string
        # for a number or 1 for true.
        text = json.dumps(data, default=str, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise InputError(f"cannot be represented as plain data: {exc}", source=source) from None
    try:
        return model.model_validate_json(text)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        # Report the most useful error first: unknown keys, then missing, then the rest.
        order = {"extra_forbidden": 0, "missing": 1}
        errors.sort(key=lambda e: order.get(e.get("type"), 2))
        err = errors[0]
        loc = _clean_loc(tuple(err.get("loc", ())))
        path = _loc_to_path(loc)
        if err.get("type") == "extra_forbidden":
            allowed = allowed_keys(model, loc[:-1])
            rule = "unknown key"
            fix = f"allowed keys here: {', '.join(allowed)}" if allowed else None
            raise InputError(rule, source=source, key=path, value=err.get("input"),
                             fix=fix) from None
        if err.get("type") == "missing":
            raise InputError("is required", source=source, key=path) from None
        more = f" (and {len(errors) - 1} more problem(s))" if len(errors) > 1 else ""
        cause = (err.get("ctx") or {}).get("error")
        if isinstance(cause, Rule):
            full = f"{path}.{cause.key}" if path and cause.key else (cause.key or path)
            if cause.value is None:
                raise InputError(cause.rule + more, source=source, key=full) from None
            raise InputError(cause.rule + more, source=source, key=full,
                             value=cause.value) from None
        raise InputError(_rule(err) + more, source=source, key=path,
                         value=err.get("input")) from None


def dump(node: Node) -> dict:
    """The node as plain JSON-safe data (the resolved config: every default filled in,
    keys under their file names, e.g. ``from`` for a range's ``from_``)."""
    return node.model_dump(mode="json")
