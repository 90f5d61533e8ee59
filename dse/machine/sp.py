"""The screen processor: stores each pixel value and its Z, ``sp.pixel_ns`` per pixel."""

from __future__ import annotations

from .unit import Unit

__all__ = ["Sp"]


class Sp(Unit):
    """Sink of the ray pipeline; records when each ray's pixel is stored."""

    name = "sp"

    def __init__(self, env, timing) -> None:
        super().__init__(env, timing)
        self.done_ps: list[int] = []     # completion time of each ray, in order
        self.latency_sum_ps = 0
        self.latency_max_ps = 0

    def run(self):
        self._check_connected(True, False)
        env = self.env
        inp = self.inp
        get = inp.store.get
        timeout = env.timeout
        ps = self.timing.interval_ps
        done = self.done_ps
        while True:
            start = yield get()        # the ray carries the time its RDP test began
            now = env.now
            inp.get_sum += now
            if self.first_in_ps is None:
                self.first_in_ps = now
            if ps:
                yield timeout(ps)
            self.busy_ps += ps
            self.rays += 1
            now = env.now
            done.append(now)
            lat = now - start
            self.latency_sum_ps += lat
            if lat > self.latency_max_ps:
                self.latency_max_ps = lat
            self.last_out_ps = now
