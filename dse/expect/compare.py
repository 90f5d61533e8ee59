"""Comparing result fields with tolerances (pure: no files, no simulation)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

from ..errors import InputError
from .spec import Tolerance

__all__ = ["Row", "compare_value", "field_value", "unit_of"]


@dataclass(frozen=True)
class Row:
    """One pinned field of one case: what was expected, what came, and the verdict."""
    case: str
    field: str
    expected: Any
    actual: Any
    ok: bool
    diff: Optional[float] = None         # actual - expected, in the field's unit
    rel: Optional[float] = None          # diff / |expected|
    allowed: Optional[float] = None      # the tolerance, in the field's unit
    unit: str = ""

    def to_json(self) -> dict:
        """The row as JSON-safe data (what ``--json`` prints per field)."""
        return {"case": self.case, "field": self.field, "expected": self.expected,
                "actual": self.actual, "ok": self.ok, "diff": self.diff, "rel": self.rel,
                "allowed": self.allowed, "unit": self.unit}


def unit_of(field: str) -> str:
    """The unit a dotted field's name carries (the project names units in keys):
    ``fraction`` for a utilisation, ``1/s``, ``ps``, ``ns``, ``s``, ``bytes``, ``dB``,
    ``rays`` or ``count``; "" when the name says none."""
    last = field.rsplit(".", 1)[-1]
    if last.startswith("utilization") or field.startswith("utilization."):
        return "fraction"
    for suffix, unit in (("_per_s", "1/s"), ("_ps", "ps"), ("_ns", "ns"), ("_s", "s"),
                         ("_bytes", "bytes"), ("bytes", "bytes"), ("_db", "dB")):
        if last.endswith(suffix):
            return unit
    if last.startswith("rays") or last in ("events", "frames"):
        return "rays" if last.startswith("rays") else "count"
    return ""


def field_value(result: dict, field: str, source: str, key: str) -> Any:
    """``result[field]``, following dots into nested objects (``units.pvm.interval_s``).

    An unknown field is an InputError at ``key`` in ``source`` naming the fields there
    are; a field that is an object or a list, not a value, is one too.
    """
    node: Any = result
    for part in field.split("."):
        if not isinstance(node, dict) or part not in node:
            known = ", ".join(sorted(k for k in (node if isinstance(node, dict) else {})
                                     if not isinstance(node[k], (dict, list))))
            raise InputError("is not a field of the result", source=source, key=key,
                             value=field, fix=f"fields here: {known}")
        node = node[part]
    if isinstance(node, (dict, list)):
        raise InputError("is an object, not a value: give a dotted path into it",
                         source=source, key=key, value=field,
                         fix=f"e.g. {field}.{next(iter(node), '...')}"
                         if isinstance(node, dict) else None)
    return node


def _number(v: Any) -> bool:
    """True for an int or float that is not a bool."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def compare_value(case: str, field: str, expected: Any, actual: Any,
                  tol: Optional[Tolerance]) -> Row:
    """The :class:`Row` of field ``field`` of ``case``: numbers pass within ``tol`` (exactly
    equal without one), other values (text, booleans) when equal.  The row carries the
    change (actual - expected, and relative to expected) and the allowed difference."""
    unit = unit_of(field)
    if _number(expected) and _number(actual):
        diff = float(actual) - float(expected)
        allowed = (tol or Tolerance()).allowed(float(expected))
        rel = diff / abs(expected) if expected else (0.0 if diff == 0 else None)
        return Row(case, field, expected, actual, abs(diff) <= allowed, diff, rel, allowed,
                   unit)
    return Row(case, field, expected, actual, expected == actual, unit=unit)
