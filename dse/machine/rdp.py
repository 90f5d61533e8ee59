"""The ray dispatch processor: tests every pixel, sets up and sends the rays that meet the volume.

The RDP scans the screen in row-major order.  Each pixel costs
``rdp_test_ps``; a dispatched ray costs ``rdp_setup_ps`` more and is then put
into the FIFO to the PVM.  While that FIFO is full the RDP waits with the
ray and tests no further pixel (it has one set-up register).  A run of
culled pixels is folded into one wait, so a culled ray costs no event; the
RDP's time per ray is therefore bursty: (culled pixels before it + 1) tests
plus one set-up.  In a multi-frame run it scans frame f once the SCU has
started it and it has finished frame f - 1.
"""

from __future__ import annotations

from .raystream import RayStream
from .timing import MachineTiming, UnitTiming
from .unit import Unit

__all__ = ["Rdp"]


class Rdp(Unit):
    """Source of the ray pipeline."""

    name = "rdp"

    def __init__(self, env, timing: UnitTiming, machine: MachineTiming,
                 streams: tuple[RayStream, ...], signals) -> None:
        super().__init__(env, timing)
        self.test_ps = machine.rdp_test_ps
        self.setup_ps = machine.rdp_setup_ps
        self.frames = machine.frames
        self.streams = streams             # one per frame
        self.signals = signals
        self.dispatch_ps: list[int] = []   # when each ray's own test began (its latency's start)
        self.sent_ps: list[int] = []       # when each ray entered the FIFO to the PVM
        self.done_ps = 0

    def run(self):
        self._check_connected(False, True)
        env = self.env
        sig = self.signals
        out = self.out
        put = out.store.put
        timeout = env.timeout
        test, setup = self.test_ps, self.setup_ps
        starts, sent = self.dispatch_ps, self.sent_ps
        items = out.store.items
        for f in range(self.frames):
            gaps = self.streams[f].gaps.tolist()
            trailing = self.streams[f].trailing
            yield sig.start[f]
            if not gaps:
                sig.fire("read_done", f)       # no ray of this frame will read the volume
            for gap in gaps:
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
                sent.append(now)
                self.blocked_ps += now - t0
                out.put_sum += now
                if len(items) > out.max_len:
                    out.max_len = len(items)
            if trailing and test:
                yield timeout(trailing * test)
                self.busy_ps += trailing * test
            sig.fire("scan_end", f)
        self.done_ps = env.now
