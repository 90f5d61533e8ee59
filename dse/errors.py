"""The one exception type for bad user input.

Every user error (a malformed file, an unknown key, a value outside its
range, impossible geometry, a missing file) becomes an :class:`InputError`.
The CLI prints ``str(error)`` on one line and exits with status 2; library
callers can catch it and read the fields.
"""

from __future__ import annotations

from typing import Any

__all__ = ["InputError"]


def _quoted(value: Any, limit: int = 80) -> str:
    """``value`` as one short line for a message: its repr, whitespace folded, cut at
    ``limit`` characters with "..."."""
    text = repr(value)
    text = " ".join(text.split())
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    return text


class InputError(Exception):
    """Bad user input: names where it is (file, key path), what it is, and the rule.

    Parameters
    ----------
    rule:
        What the value must satisfy, phrased as a rule ("must be > 0").
    source:
        The file (or ``"--set"`` / ``"command line"``) the value came from.
    key:
        Dotted key path inside the file (``"vcp.node_latency_ns"``), or ``""``.
    value:
        The offending value (any object; rendered with its repr, folded to one short line).
    fix:
        Optional hint on how to fix it.
    """

    _MISSING = object()

    def __init__(self, rule: str, *, source: str | None = None, key: str = "",
                 value: Any = _MISSING, fix: str | None = None) -> None:
        self.rule = rule
        self.source = source
        self.key = key
        self.value = value
        self.fix = fix
        super().__init__(self._render())

    def _render(self) -> str:
        where = []
        if self.source:
            where.append(str(self.source))
        if self.key:
            where.append(self.key)
        head = ": ".join(where)
        if self.value is not InputError._MISSING:
            head = f"{head} = {_quoted(self.value)}" if head else _quoted(self.value)
        msg = f"{head}: {self.rule}" if head else self.rule
        if self.fix:
            msg += f" ({self.fix})"
        return msg

    def with_source(self, source: str) -> "InputError":
        """The same error, attributed to ``source`` when it had none."""
        if self.source:
            return self
        return InputError(self.rule, source=source, key=self.key, value=self.value, fix=self.fix)
