"""The screen processor: stores each pixel value and its Z, then filters the frame.

Storing a pixel takes ``sp.pixel_ns``.  After a frame's last pixel (and once
the RDP has tested the frame's last pixel) the SP filters the screen for
``sp.frame_filter_ns``; the frame ends when the filter does.  With one screen
memory the SP stores no pixel of the next frame until the filter is done, so
the pipeline backs up behind it; with ``sp.double_buffer`` the next frame's
pixels go to the other memory while a separate filter engine works, and only
wait for the filter of the frame before last (which used that memory).
With several ray pipelines the SP stores the pixels in scan order, taking each
from the FIFO of the pipeline that computed it.
"""

from __future__ import annotations

from .unit import Unit

__all__ = ["Sp"]


class Sp(Unit):
    """Sink of the ray pipeline; records when each ray's pixel is stored."""

    name = "sp"

    def __init__(self, env, timing, machine, frame_lanes: tuple[list, ...], signals) -> None:
        super().__init__(env, timing)
        self.inps = []
        self.filter_ps = machine.filter_ps
        self.double = machine.double_buffer
        self.frames = machine.frames
        self.frame_lanes = frame_lanes     # per frame: the lane of each of its rays
        self.signals = signals
        self.done_ps: list[int] = []     # completion time of each ray, in order
        self.latency_sum_ps = 0
        self.latency_max_ps = 0
        self.filter_busy_ps = 0

    def connect(self, inp, out) -> None:
        """``inp``: the FIFO from the VCP, or a list of one per lane."""
        self.inps = list(inp) if isinstance(inp, (list, tuple)) else [inp]
        self.inp = self.inps[0] if self.inps else None
        self.out = out

    def run(self):
        """The SP's process: take each frame's rays from the pipelines in scan order,
        store each pixel in ``interval_ps``, and end the frame (filtering it first on
        one screen memory) once its last pixel is stored and the RDP has scanned it."""
        self._check_connected(True, False)
        env = self.env
        sig = self.signals
        inps = self.inps
        gets = [i.store.get for i in inps]
        timeout = env.timeout
        ps = self.timing.interval_ps
        done = self.done_ps
        F = self.filter_ps
        # The frame whose filter must be over before this frame's pixels are stored.
        back = 2 if self.double else 1
        for f, lanes in enumerate(self.frame_lanes):
            if F and f >= back:
                yield sig.end[f - back]
            for p in lanes:
                start = yield gets[p]()    # the ray carries the time its RDP test began
                now = env.now
                inps[p].get_sum += now
                if self.first_in_ps is None:
                    self.first_in_ps = now
                if ps:
                    yield timeout(ps)
                    now += ps              # the timeout ends exactly then
                self.busy_ps += ps
                self.rays += 1
                done.append(now)
                lat = now - start
                self.latency_sum_ps += lat
                if lat > self.latency_max_ps:
                    self.latency_max_ps = lat
                self.last_out_ps = now
            sig.fire("stored", f)
            if F and not self.double:
                yield from self._filter(f)

    def filter_run(self):
        """The separate filter engine of a double-buffered SP: frames in order."""
        sig = self.signals
        for f in range(self.frames):
            yield sig.stored[f]
            yield from self._filter(f)

    def _filter(self, f: int):
        sig = self.signals
        yield sig.scan_end[f]
        yield self.env.timeout(self.filter_ps)
        self.filter_busy_ps += self.filter_ps
        sig.fire("end", f)
