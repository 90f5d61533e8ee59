"""The rows of a check or a diff as a text table."""

from __future__ import annotations

from typing import Sequence

from .compare import Row

__all__ = ["rows_table"]


def _num(v) -> str:
    """A value for the table: ints with thousands separators, floats to 9 digits."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    return f"{v:,}" if isinstance(v, int) else f"{v:.9g}"


def _signed(v) -> str:
    """A change with its sign, to 6 digits; "" for None."""
    return "" if v is None else f"{v:+.6g}"


def rows_table(rows: Sequence[Row], headers=("case", "field", "expected", "actual"),
               tolerance: bool = True) -> str:
    """Aligned columns: case, field, the two values, the change (in the field's unit and
    relative), the tolerance and the unit."""
    head = list(headers) + ["change", "relative"] + (["tolerance"] if tolerance else []) + \
        ["unit"]
    body = []
    for r in rows:
        change = _signed(r.diff) if r.diff is not None else ("" if r.ok else "differs")
        rel = f"{r.rel:+.3%}" if r.rel is not None else ""
        line = [r.case, r.field, _num(r.expected), _num(r.actual), change, rel]
        if tolerance:
            line.append(f"±{r.allowed:.3g}" if r.allowed is not None else "equal")
        body.append(line + [r.unit])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    lines = [fmt.format(*head), fmt.format(*("-" * w for w in widths))]
    lines += [fmt.format(*line).rstrip() for line in body]
    return "\n".join(lines)
