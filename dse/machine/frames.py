"""Frame-level signals between the units of a multi-frame run (``run.frames``).

Frames follow each other through the same pipeline.  These kernel events
carry what one unit must know of another at frame boundaries:

* ``start[f]``     the SCU has loaded frame f's volume: the RDP may scan it;
* ``read_done[f]`` the PVM (every PVM, with several pipelines) has read the last
  voxels of frame f (its volume buffer is free for the next load);
* ``scan_end[f]``  the RDP (every RDP) has tested frame f's last pixel;
* ``stored[f]``    the SP has stored frame f's last pixel;
* ``end[f]``       frame f is finished (filtered when ``sp.frame_filter_ns``).

Each list holds one kernel event per frame; a unit waits by yielding it.
"""

from __future__ import annotations

__all__ = ["FrameSignals"]


class FrameSignals:
    """One event per frame for each frame-boundary signal, plus the times they fired."""

    def __init__(self, env, frames: int) -> None:
        self.env = env
        self.frames = frames
        self.start = [env.event() for _ in range(frames)]
        self.read_done = [env.event() for _ in range(frames)]
        self.scan_end = [env.event() for _ in range(frames)]
        self.stored = [env.event() for _ in range(frames)]
        self.end = [env.event() for _ in range(frames)]
        self.times: dict[str, list[int]] = {k: [] for k in
                                            ("start", "read_done", "scan_end", "stored", "end")}
        self._left: dict[tuple[str, int], int] = {}

    def fire(self, name: str, f: int) -> None:
        """Trigger signal ``name`` of frame ``f`` now, and record when."""
        getattr(self, name)[f].succeed()
        self.times[name].append(self.env.now)

    def count_down(self, name: str, f: int, total: int) -> None:
        """One of ``total`` parties (RDPs, PVM lanes) is done with frame ``f``: fire
        signal ``name`` of that frame when the last one is."""
        key = (name, f)
        left = self._left.get(key, total) - 1
        self._left[key] = left
        if left == 0:
            self.fire(name, f)
