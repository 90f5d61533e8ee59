"""A pipelined unit: a new ray every ``interval``, each ray inside for at least ``latency``.

Used by the LUT stage and the VCP tree.  The exact rule (docs/machine-model.md,
"Pipelined units and FIFOs"), for ray j of a unit with interval I, latency L
and capacity C (``UnitTiming.capacity``, ceil(L / I)):

    take_j  = max(ray j is in the input FIFO, take_{j-1} + I, leave_{j-C})
    leave_j = max(take_j + L, ray j-F has left the output FIFO of depth F)

The unit is busy for I per ray; the rest of the latency is a delay line whose
rays keep their order.  A ray that reaches the end of the line while the
output FIFO is full waits there (blocked time), still holding one of the C
places; when all C are taken the unit takes no new ray.  With C = 1 (an
unpipelined unit, L = I) this is blocking after service.
"""

from __future__ import annotations

from .unit import PlacedUnit

__all__ = ["PipelinedStage"]


class PipelinedStage(PlacedUnit):
    """Generic pipelined stage on the ray stream."""

    def run(self):
        """The stage's process: take a ray when a place is free, hold it its latency,
        hand it to the next FIFO; a new ray every ``interval_ps`` at most."""
        self._check_connected(True, True)
        env = self.env
        inp, out = self.inp, self.out
        get, put = inp.store.get, out.store.put
        items = out.store.items
        timeout = env.timeout
        ii = self.timing.interval_ps
        tail = self.timing.latency_ps - ii
        if tail <= 0:
            # One place: take, serve, wait for room downstream, take the next.
            # (Unit._stored inlined: the time after a timeout of ii is known.)
            while True:
                ray = yield get()
                now = env.now
                inp.get_sum += now
                if self.first_in_ps is None:
                    self.first_in_ps = now
                if ii:
                    yield timeout(ii)
                    now += ii
                self.busy_ps += ii
                self.rays += 1
                yield put(ray)
                t = env.now
                self.blocked_ps += t - now
                out.put_sum += t
                self.last_out_ps = t
                n = len(items)
                if n > out.max_len:
                    out.max_len = n
        cap = self.timing.capacity
        ready = self._ready
        while True:
            if self.inside >= cap:
                self._room = env.event()
                yield self._room
            ray = yield get()
            now = env.now
            inp.get_sum += now
            if self.first_in_ps is None:
                self.first_in_ps = now
            self.inside += 1
            if ii:
                yield timeout(ii)
            self.busy_ps += ii
            self.rays += 1
            # The delay line: one timeout whose callback offers the ray downstream
            # (cheaper than a process per ray).
            timeout(tail, ray).callbacks.append(ready)

    def _ready(self, event) -> None:
        """A ray reached the end of the delay line: offer it to the next FIFO."""
        t = self.env.now
        store = self.out.store
        put = store.put(event.value)
        if put.triggered:
            # _left(t) and Unit._stored(t), inlined: the ray is in at once.
            out = self.out
            out.put_sum += t
            self.last_out_ps = t
            n = len(store.items)
            if n > out.max_len:
                out.max_len = n
            self.inside -= 1
            room = self._room
            if room is not None:
                self._room = None
                room.succeed()
        else:
            put.callbacks.append(lambda _e, t0=t: self._left(t0))
