"""The system control unit: starts each frame, after loading its volume when asked.

Frame 0's volume is sent over the host link first when ``host.load_volume``
or ``host.reload_per_frame`` is set; with ``host.reload_per_frame`` every later
frame's volume is sent too.  The link carries one load at a time.  A load
writes a volume buffer, so it waits until the PVM has read the last ray of
the frame that used that buffer: the previous frame (one buffer), or the one
before it with ``host.overlap`` (two buffers, the next frame's volume loaded
while the current one renders).  Frame f may be scanned once its load is done.
"""

from __future__ import annotations

__all__ = ["Scu"]


class Scu:
    """Frame starts and volume loads."""

    name = "scu"

    def __init__(self, env, machine, signals) -> None:
        self.env = env
        self.load_ps = machine.load_ps
        self.reload_ps = machine.reload_ps
        self.overlap = machine.overlap
        self.frames = machine.frames
        self.signals = signals
        self.busy_ps = 0
        self.load_start_ps: list[int] = []

    def run(self):
        """The SCU's process: per frame, load the volume over the host link when asked
        (after the buffer it overwrites has been read), then signal the frame's start."""
        env, sig = self.env, self.signals
        for f in range(self.frames):
            load = self.load_ps if f == 0 else self.reload_ps
            if load:
                # The buffer this load writes must have been read to the end.
                prior = f - 2 if self.overlap else f - 1
                if prior >= 0:
                    yield sig.read_done[prior]
                self.load_start_ps.append(env.now)
                yield env.timeout(load)
                self.busy_ps += load
            sig.fire("start", f)
