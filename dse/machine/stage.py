"""A pipelined unit: busy for ``interval`` per ray, the ray leaves ``latency`` after entering.

Used by the LUT stage and the VCP tree (and the PVM, whose interval equals its
latency).  The part of the latency beyond the interval is a pure delay line
whose rays keep their order; a ray that reaches a full downstream FIFO waits
at the line's end, and the unit counts that wait as blocked time.
"""

from __future__ import annotations

from .unit import Unit

__all__ = ["PipelinedStage"]


class PipelinedStage(Unit):
    """Generic pipelined stage on the ray stream."""

    def run(self):
        self._check_connected(True, True)
        env = self.env
        inp, out = self.inp, self.out
        get, put = inp.store.get, out.store.put
        timeout = env.timeout
        ii = self.timing.interval_ps
        tail = self.timing.latency_ps - ii
        while True:
            ray = yield get()
            now = env.now
            inp.get_sum += now
            if self.first_in_ps is None:
                self.first_in_ps = now
            if ii:
                yield timeout(ii)
            self.busy_ps += ii
            self.rays += 1
            if tail > 0:
                # The rest of the latency is a delay line: one timeout whose callback
                # offers the ray downstream (cheaper than a process per ray).
                timeout(tail, ray).callbacks.append(self._ready)
            else:
                t0 = env.now
                yield put(ray)
                self._stored(t0)

    def _ready(self, event) -> None:
        """A ray reached the end of the delay line: offer it to the next FIFO."""
        t0 = self.env.now
        put = self.out.store.put(event.value)
        if put.triggered:
            self._stored(t0)
        else:
            put.callbacks.append(lambda _e, t0=t0: self._stored(t0))

    def _stored(self, t0: int) -> None:
        """Book-keeping once a ray is in the next FIFO (it waited since ``t0``)."""
        out = self.out
        now = self.env.now
        self.blocked_ps += now - t0
        out.put_sum += now
        self.last_out_ps = now
        n = len(out.store.items)
        if n > out.max_len:
            out.max_len = n
