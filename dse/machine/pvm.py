"""The parallel volume memory: n VMU nodes read one voxel each per memory cycle.

All nodes work on the same ray at once, so the PVM's time per ray is the
memory cycles one node needs for it: ceil(n / nodes) planes, times 4 reads per
plane for the continuous model on single-ported banks (1 with split banks or
the discrete model); with a skewed memory, the accesses of the ray's busiest
module (``RayStream.pvm_cycles``, from ``dse.machine.skew``).  The PVM holds
one ray: it takes a ray, reads its voxels, waits for room in the FIFO to the
LUT, then takes the next (blocking after service).  With DRAM refresh on, the
reads also wait for refreshes (``refresh.Banks``); in a multi-frame run the
PVM signals when it has read the last ray of each frame, which frees that
frame's volume buffer.  With several pipelines each has its own PVM and banks.
"""

from __future__ import annotations

from .refresh import Banks
from .unit import Unit

__all__ = ["Pvm"]


class Pvm(Unit):
    """The VMU nodes of one pipeline as one stage on the ray stream."""

    name = "pvm"

    def __init__(self, env, timing, machine, frame_cycles: tuple[list, ...],
                 signals=None, lanes_reading: tuple[int, ...] = ()) -> None:
        super().__init__(env, timing)
        self.cycle_ps = machine.memory_cycle_ps
        self.banks = (Banks(machine.memory_cycle_ps, machine.refresh_interval_ps,
                            machine.refresh_ps, machine.refresh_phase_ps)
                      if machine.refresh_on else None)
        self.frame_cycles = frame_cycles   # per frame: memory cycles of each of its rays
        self.signals = signals   # FrameSignals when someone waits for read_done
        self.lanes_reading = lanes_reading  # per frame: pipelines with rays in it
        self.last_read_ps = 0    # when the last ray's reads ended

    def run(self):
        self._check_connected(True, True)
        env = self.env
        inp, out = self.inp, self.out
        get, put = inp.store.get, out.store.put
        timeout = env.timeout
        banks, c = self.banks, self.cycle_ps
        signals = self.signals
        for f, cycles in enumerate(self.frame_cycles):
            d = len(cycles)
            for j, cyc in enumerate(cycles):
                ray = yield get()
                now = env.now
                inp.get_sum += now
                if self.first_in_ps is None:
                    self.first_in_ps = now
                work = cyc * c if banks is None else banks.serve(now, cyc) - now
                if work:
                    yield timeout(work)
                self.busy_ps += work
                self.rays += 1
                self.last_read_ps = env.now
                if signals is not None and j == d - 1:
                    signals.count_down("read_done", f, self.lanes_reading[f])
                t0 = env.now
                yield put(ray)
                self._stored(t0)
