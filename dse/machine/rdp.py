"""The ray dispatch processor: tests every pixel, sets up and sends the rays that meet the volume.

The RDP scans the screen in row-major order.  Each pixel costs
``rdp_test_ps``; a dispatched ray costs ``rdp_setup_ps`` more and is then put
into the FIFO to the PVM (blocking while it is full).  A run of culled pixels
is folded into one wait, so a culled ray costs no event at all.
"""

from __future__ import annotations

from .raystream import RayStream
from .timing import MachineTiming, UnitTiming
from .unit import Unit

__all__ = ["Rdp"]


class Rdp(Unit):
    """Source of the ray pipeline."""

    name = "rdp"

    def __init__(self, env, timing: UnitTiming, machine: MachineTiming, stream: RayStream,
                 start_event=None) -> None:
        super().__init__(env, timing)
        self.test_ps = machine.rdp_test_ps
        self.setup_ps = machine.rdp_setup_ps
        self.stream = stream
        self.start_event = start_event
        self.dispatch_ps: list[int] = []   # when each ray's test began (its latency's start)
        self.done_ps = 0

    def run(self):
        self._check_connected(False, True)
        env = self.env
        if self.start_event is not None:
            yield self.start_event
        out = self.out
        put = out.store.put
        timeout = env.timeout
        test, setup = self.test_ps, self.setup_ps
        starts = self.dispatch_ps
        items = out.store.items
        for gap in self.stream.gaps.tolist():
            # Culled pixels before this ray: their tests, then this ray's own test and set-up.
            if gap > 1 and test:
                yield timeout((gap - 1) * test)
            starts.append(env.now)
            work = test + setup
            if work:
                yield timeout(work)
            self.busy_ps += (gap - 1) * test + work
            self.rays += 1
            t0 = env.now
            yield put(starts[-1])
            now = env.now
            self.blocked_ps += now - t0
            out.put_sum += now
            if len(items) > out.max_len:
                out.max_len = len(items)
        if self.stream.trailing and test:
            yield timeout(self.stream.trailing * test)
            self.busy_ps += self.stream.trailing * test
        self.done_ps = env.now
