"""The assembled machine on the event kernel: build, connect and run its units.

    SCU -> RDP -> [fifo] -> PVM -> [fifo] -> LUT -> [fifo] -> VCP -> [fifo] -> SP

(with ``pvm.count`` = k, k copies of the PVM -> LUT -> VCP pipeline and their FIFOs,
fed by one RDP or by k, into the one SP: ``dse.machine.lanes``).

A run covers ``run.frames`` frames of the same ray stream, back to back.
Frame f ends when the SP has stored (and filtered) its last pixel and the
RDP has tested its last pixel; the first frame starts at t = 0, so its end
includes the SCU's volume load.  The reported frame time is the first
frame's end for one frame, and the steady-state period (end of the last frame
minus end of the one before) for more.  :mod:`dse.tiers.event` turns a finished run
into the event tier's result, the reference for every other tier.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .fifo import Fifo, LaneFifos
from .frames import FrameSignals
from .lanes import lane_plan
from .lut import Lut
from .pvm import Pvm
from .raycost import for_stream, pvm_slots, rdp_extra_by_rdp
from .raystream import RayStream
from .rdp import RayLog, Rdp, rdp_frames
from .scu import Scu
from .sp import Sp
from .timing import UNIT_ORDER, MachineTiming
from .vcp import Vcp

__all__ = ["run_event", "EventRun", "default_kernel", "frame_ends"]


def default_kernel():
    """The project's own event kernel (``dse.sim``)."""
    from .. import sim
    return sim


def frame_ends(stored: list[int], scan_end: list[int], filter_ps: int) -> list[int]:
    """End of each frame without a filter: max(stored_f, scan_end_f, end_{f-1}).

    (With a filter the SP signals each frame's end itself.)
    """
    ends, last = [], 0
    for a, b in zip(stored, scan_end):
        last = max(a, b, last) + filter_ps
        ends.append(last)
    return ends


@dataclass
class EventRun:
    """The units and signals of one finished event run (for collecting and for sampling).

    ``units`` are the first pipeline's (RDP, PVM, LUT, VCP, SP) and ``fifos`` the four
    FIFOs between them (with several pipelines, each a ``LaneFifos`` view of its copies
    in scan order); ``all_units`` and ``all_fifos`` hold every instance, by unit and
    FIFO name.
    """
    timing: MachineTiming
    stream: RayStream
    rdp: Rdp
    pvm: Pvm
    units: list
    fifos: list
    scu: Scu
    signals: FrameSignals
    events: int | None
    all_units: dict = None
    all_fifos: dict = None
    log: RayLog = None

    @property
    def ends_ps(self) -> list[int]:
        """End of every frame (ps from t = 0)."""
        t = self.signals.times
        if self.timing.filter_ps:
            return list(t["end"])
        return frame_ends(t["stored"], t["scan_end"], 0)

    @property
    def last_read_ps(self) -> int:
        """When the last memory read of the run ended (any pipeline)."""
        return max(p.last_read_ps for p in self.all_units["pvm"])


def _frame_cycles(stream: RayStream, timing: MachineTiming, idx: np.ndarray) -> list:
    """(cycles, slot ps) of each of the rays ``idx`` of ``stream`` (dse.machine.raycost)."""
    cycles, slot = pvm_slots(timing, stream)
    return list(zip(cycles[idx].tolist(), slot[idx].tolist()))


def run_event(timing: MachineTiming, stream: RayStream, kernel=None,
              frame_streams: tuple[RayStream, ...] | None = None) -> EventRun:
    """Build, connect and run the machine for ``timing.frames`` frames.

    Every frame scans ``stream``, unless ``frame_streams`` gives one stream per
    frame (the sampled tier runs pieces of two frames that way; ``stream`` is then
    None).  ``timing`` is adapted to ``stream`` (:func:`dse.machine.raycost.for_stream`,
    no work when it already is); ``kernel`` is the event kernel (default :mod:`dse.sim`).
    Returns the finished run, whose units hold their counters (:func:`dse.tiers.event.
    collect` reads them).
    """
    kernel = kernel or default_kernel()
    timing = for_stream(timing, stream)       # (None: the pieces of frame_streams, done)
    env = kernel.Environment()
    streams = tuple(frame_streams) if frame_streams is not None else (stream,) * timing.frames
    if len(streams) != timing.frames:
        raise ValueError(f"{len(streams)} frame streams for {timing.frames} frames")
    K, R = timing.lanes, timing.rdps
    plans = [lane_plan(s, K, R) for s in streams]
    rays = [s.dispatched for s in streams]
    offsets = np.concatenate([[0], np.cumsum(rays)[:-1]]).astype(np.int64).tolist()
    log = RayLog(int(sum(rays)))
    # build
    signals = FrameSignals(env, timing.frames)
    scu = Scu(env, timing, signals)
    empty = tuple(d == 0 for d in rays)
    rdps = [Rdp(env, timing.unit("rdp"), timing, fr, signals, log, empty, R)
            for fr in rdp_frames(plans, offsets, R,
                                 [rdp_extra_by_rdp(timing, s, pl.rdp, R)
                                  for s, pl in zip(streams, plans)])]
    needs_read_done = timing.reload_ps > 0 and timing.frames > 1
    lane_idx = [[pl.lane_rays(p) for pl in plans] for p in range(K)]
    reading = tuple(sum(1 for p in range(K) if lane_idx[p][f].size) for f in range(len(plans)))
    pvms = [Pvm(env, timing.unit("pvm"), timing,
                tuple(_frame_cycles(s, timing, lane_idx[p][f]) for f, s in enumerate(streams)),
                signals if needs_read_done else None, reading) for p in range(K)]
    luts = [Lut(env, timing.unit("lut")) for _ in range(K)]
    vcps = [Vcp(env, timing.unit("vcp")) for _ in range(K)]
    sp = Sp(env, timing.unit("sp"), timing, tuple(pl.lane.tolist() for pl in plans), signals)
    # connect
    names = [f"{a}->{b}" for a, b in zip(UNIT_ORDER, UNIT_ORDER[1:])]
    fifos = {nm: [Fifo(kernel, env, nm, depth) for _ in range(K)]
             for nm, depth in zip(names, timing.fifo_depths)}
    to_pvm, to_lut, to_vcp, to_sp = (fifos[nm] for nm in names)
    for r, rdp in enumerate(rdps):
        rdp.connect(None, to_pvm if R == 1 else [to_pvm[r]])
    for p in range(K):
        pvms[p].connect(to_pvm[p], to_lut[p])
        luts[p].connect(to_lut[p], to_vcp[p])
        vcps[p].connect(to_vcp[p], to_sp[p])
    sp.connect(to_sp, None)
    # run
    env.process(scu.run())
    for u in rdps + pvms + luts + vcps + [sp]:
        env.process(u.run())
    if timing.filter_ps and timing.double_buffer:
        env.process(sp.filter_run())
    env.run()
    all_units = {"rdp": rdps, "pvm": pvms, "lut": luts, "vcp": vcps, "sp": [sp]}
    if K == 1:
        seen = [fifos[nm][0] for nm in names]
    else:
        # One FIFO per unit boundary, as with one pipeline: the copies in scan order.
        lane = np.concatenate([pl.lane for pl in plans]) if plans else np.zeros(0, np.int64)
        local = np.zeros(lane.shape[0], dtype=np.int64)
        for p in range(K):
            idx = np.flatnonzero(lane == p)
            local[idx] = np.arange(idx.size)
        seen = [LaneFifos(nm, fifos[nm], lane.tolist(), local.tolist()) for nm in names]
    return EventRun(timing=timing, stream=stream, rdp=rdps[0], pvm=pvms[0],
                    units=[rdps[0], pvms[0], luts[0], vcps[0], sp],
                    fifos=seen, scu=scu, signals=signals,
                    events=getattr(env, "events_processed", None), all_units=all_units,
                    all_fifos=fifos, log=log)
