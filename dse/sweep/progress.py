"""A one-line progress bar with rate and ETA, on stderr, only when stderr is a terminal."""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO

__all__ = ["Progress", "format_duration"]

_WIDTH = 24
_INTERVAL_S = 0.1   # redraw at most ten times a second: drawing must not slow the sweep


def format_duration(seconds: float) -> str:
    """``1:02:03``, ``2:03`` or ``4.2s``."""
    if seconds < 60:
        return f"{seconds:.1f}s"
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """``update(done, failed)`` redraws; ``close()`` clears the line.

    Disabled (every call a no-op) when ``enabled`` is false or the stream is
    not a terminal, so logs and pipes never see control characters.
    """

    def __init__(self, total: int, *, enabled: bool = True, stream: Optional[TextIO] = None,
                 clock=time.monotonic, what: str = "points") -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", lambda: False)
        self.enabled = bool(enabled and total > 0 and isatty())
        self.total = total
        self.what = what
        self.clock = clock
        self.t0 = clock()
        self._last = -1.0
        self._shown = False

    def line(self, done: int, failed: int, now: float) -> str:
        """The text of the bar for ``done`` of ``total`` points at time ``now``."""
        frac = done / self.total if self.total else 1.0
        filled = int(frac * _WIDTH)
        elapsed = max(now - self.t0, 1e-9)
        rate = done / elapsed
        eta = (self.total - done) / rate if rate > 0 else None
        bar = "#" * filled + "-" * (_WIDTH - filled)
        text = (f"[{bar}] {done}/{self.total} {self.what} {100 * frac:5.1f}%  {rate:,.0f}/s  "
                f"ETA {format_duration(eta) if eta is not None else '?'}")
        if failed:
            text += f"  {failed} failed"
        return text

    def update(self, done: int, failed: int = 0, force: bool = False) -> None:
        if not self.enabled:
            return
        now = self.clock()
        if not force and now - self._last < _INTERVAL_S:
            return
        self._last = now
        self.stream.write("\r" + self.line(done, failed, now) + "\x1b[K")
        self.stream.flush()
        self._shown = True

    def close(self) -> None:
        if self.enabled and self._shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
