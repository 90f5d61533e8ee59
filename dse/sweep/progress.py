"""Progress of long work on stderr: a redrawn bar on a terminal, plain lines in a log.

On a terminal: one line redrawn in place (bar, done/total, rate, ETA).  When
stderr is not a terminal (a log file, a pipe, CI): a plain line every
``LOG_INTERVAL_S`` seconds with the same figures and no control characters,
so long work is never silent.
"""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO

__all__ = ["Progress", "format_duration", "format_rate", "LOG_INTERVAL_S"]

_WIDTH = 24
_INTERVAL_S = 0.1   # redraw at most ten times a second: drawing must not slow the sweep
#: Seconds between plain progress lines when stderr is not a terminal.
LOG_INTERVAL_S = 5.0


def format_rate(per_s: float) -> str:
    """``1,234/s``, ``12.3/s`` or ``0.31/s``: never ``0/s`` for a slow but moving rate."""
    if per_s >= 100:
        return f"{per_s:,.0f}/s"
    if per_s >= 10:
        return f"{per_s:.1f}/s"
    return f"{per_s:.2g}/s"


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

    Disabled (every call a no-op) when ``enabled`` is false.  On a stream that
    is not a terminal it writes a plain line (no control characters) at most
    every ``LOG_INTERVAL_S`` seconds instead of redrawing.
    """

    def __init__(self, total: int, *, enabled: bool = True, stream: Optional[TextIO] = None,
                 clock=time.monotonic, what: str = "points") -> None:
        """A bar for ``total`` items on ``stream`` (default stderr), timed by ``clock``;
        ``what`` names the items in the line."""
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", lambda: False)
        self.tty = bool(isatty())
        self.enabled = bool(enabled and total > 0)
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
        text = (f"[{bar}] {done}/{self.total} {self.what} {100 * frac:5.1f}%  "
                f"{format_rate(rate)}  "
                f"ETA {format_duration(eta) if eta is not None else '?'}")
        if failed:
            text += f"  {failed} failed"
        return text

    def update(self, done: int, failed: int = 0, force: bool = False) -> None:
        """Show ``done`` of ``total`` (and ``failed``): redrawn at most every 0.1 s on a
        terminal, a plain line every LOG_INTERVAL_S otherwise; ``force`` draws now."""
        if not self.enabled:
            return
        now = self.clock()
        if not self.tty:
            last = self.t0 if self._last < 0 else self._last
            if now - last < LOG_INTERVAL_S and not (force and self._shown):
                return
            self._last = now
            text = self.line(done, failed, now).split("] ", 1)[1]
            self.stream.write(f"progress: {text}  (elapsed {format_duration(now - self.t0)})\n")
            self.stream.flush()
            self._shown = True
            return
        if not force and now - self._last < _INTERVAL_S:
            return
        self._last = now
        self.stream.write("\r" + self.line(done, failed, now) + "\x1b[K")
        self.stream.flush()
        self._shown = True

    def close(self) -> None:
        """Clear the bar's line on a terminal (a log keeps its lines)."""
        if self.enabled and self._shown and self.tty:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
