"""The parallel volume memory: n VMU nodes read one voxel each per memory cycle.

All nodes work on the same ray at once, so the PVM's time per ray is the
memory cycles one node needs for it: ceil(n / nodes) planes, times 4 reads per
plane for the continuous model on single-ported banks (1 with split banks or
the discrete model); with a skewed memory, the accesses of the ray's busiest
module (``RayStream.pvm_cycles``, from ``dse.machine.skew``); with page-mode
DRAM, the slowest node's burst of row hits and misses (``RayStream.pvm_ps``).
With DRAM refresh on, the reads also wait for refreshes (``refresh.Banks``); in a
multi-frame run the PVM signals when it has read the last ray of each frame,
which frees that frame's volume buffer.  With several pipelines each has its own
PVM and banks.

Access time apart from the cycle (``memory.access_ns``): ray j's data is out
``access - cycle`` after its reads' last cycle slot ends (e_j).  The PVM takes
ray j once the banks are free (e_{j-1}) and it holds fewer than C rays (C =
``UnitTiming.capacity``: 1, or more when the access outlasts the cycle and the
addresses of the next ray go out while the last data is on its way):

    take_j  = max(ray j in the input FIFO, e_{j-1}, leave_{j-C})
    e_j     = take_j + the ray's reads (refresh-aware)
    leave_j = max(e_j + access - cycle, room in the FIFO to the LUT)

With access = cycle (the default) the PVM blocks after service: a ray leaves its slot only
when the FIFO to the LUT has room.
"""

from __future__ import annotations

from .refresh import Banks
from .unit import PlacedUnit

__all__ = ["Pvm"]


class Pvm(PlacedUnit):
    """The VMU nodes of one pipeline as one stage on the ray stream."""

    name = "pvm"

    def __init__(self, env, timing, machine, frame_cycles: tuple[list, ...],
                 signals=None, lanes_reading: tuple[int, ...] = ()) -> None:
        super().__init__(env, timing)
        self.cycle_ps = machine.memory_cycle_ps
        self.offset_ps = machine.pvm_offset_ps
        self.banks = (Banks(machine.memory_cycle_ps, machine.refresh_interval_ps,
                            machine.refresh_ps, machine.refresh_phase_ps)
                      if machine.refresh_on else None)
        # per frame: (memory cycles, slot ps) of each of its rays (dse.machine.raycost)
        self.frame_cycles = frame_cycles
        self.signals = signals   # FrameSignals when someone waits for read_done
        self.lanes_reading = lanes_reading  # per frame: pipelines with rays in it
        self.last_read_ps = 0    # when the last ray's reads ended

    def run(self):
        """The PVM's process: take a ray, read its cycles' worth of planes (waiting for
        the refreshes that fall due), hand it on.  Without an access offset or refresh
        a plainer loop runs, equal event for event (tests/machine/test_fast_paths.py)."""
        self._check_connected(True, True)
        if self.offset_ps == 0 and self.banks is None:
            return self._run_plain()
        return self._run_general()

    def _run_plain(self):
        """The common case (access = cycle, no refresh), with the bookkeeping of
        ``_read_done`` and ``_left`` inlined: the same kernel calls in the same
        order as ``_run_general``, fewer Python calls per ray."""
        env = self.env
        inp, out = self.inp, self.out
        get, put = inp.store.get, out.store.put
        items = out.store.items
        timeout = env.timeout
        signals = self.signals
        for f, cycles in enumerate(self.frame_cycles):
            last = len(cycles) - 1
            for j, (cyc, slot) in enumerate(cycles):
                # One place (capacity 1 here): it is free again when the loop comes back.
                ray = yield get()
                now = env.now
                inp.get_sum += now
                if self.first_in_ps is None:
                    self.first_in_ps = now
                work = cyc * slot
                self.busy_ps += work
                self.rays += 1
                if work:
                    yield timeout(work)
                    now += work            # the timeout ends exactly then
                self.last_read_ps = now
                if signals is not None and j == last:
                    signals.count_down("read_done", f, self.lanes_reading[f])
                yield put(ray)
                t = env.now
                # _stored(now), inlined
                self.blocked_ps += t - now
                out.put_sum += t
                self.last_out_ps = t
                n = len(items)
                if n > out.max_len:
                    out.max_len = n

    def _run_general(self):
        env = self.env
        inp, out = self.inp, self.out
        get, put = inp.store.get, out.store.put
        timeout = env.timeout
        banks = self.banks
        off = self.offset_ps
        cap = self.timing.capacity
        for f, cycles in enumerate(self.frame_cycles):
            d = len(cycles)
            for j, (cyc, slot) in enumerate(cycles):
                if self.inside >= cap:
                    self._room = env.event()
                    yield self._room
                ray = yield get()
                now = env.now
                inp.get_sum += now
                if self.first_in_ps is None:
                    self.first_in_ps = now
                end = now + cyc * slot if banks is None else banks.serve(now, cyc, slot)
                work = end - now
                self.busy_ps += work
                self.rays += 1
                self.inside += 1
                if off >= 0:
                    if work:
                        yield timeout(work)
                    self._read_done(f, j, d)
                    if off:
                        # The data is on its way: the banks take the next ray meanwhile.
                        timeout(off, ray).callbacks.append(self._ready)
                    else:
                        t0 = env.now
                        yield put(ray)
                        self._left(t0)
                else:
                    # The data is out before the cycle ends (the bank still precharges).
                    lead = max(0, work + off)
                    if lead:
                        yield timeout(lead)
                    t0 = env.now
                    yield put(ray)
                    self._left(t0)
                    if env.now < end:
                        yield timeout(end - env.now)
                    self._read_done(f, j, d)

    def _read_done(self, f: int, j: int, d: int) -> None:
        self.last_read_ps = self.env.now
        if self.signals is not None and j == d - 1:
            self.signals.count_down("read_done", f, self.lanes_reading[f])

    def _ready(self, event) -> None:
        """A ray's data is out: offer it to the FIFO to the LUT."""
        t0 = self.env.now
        p = self.out.store.put(event.value)
        if p.triggered:
            self._left(t0)
        else:
            p.callbacks.append(lambda _e, t0=t0: self._left(t0))
