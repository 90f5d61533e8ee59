"""The ray dispatch processor: tests every pixel, sets up and sends the rays that meet the volume.

The RDP scans the screen in row-major order.  Each pixel costs
``rdp_test_ps``; a dispatched ray costs ``rdp_setup_ps`` more and is then put
into the FIFO to the PVM.  While that FIFO is full the RDP waits with the
ray and tests no further pixel (it has one set-up register).  A run of
culled pixels is folded into one wait, so a culled ray costs no event; the
RDP's time per ray is therefore bursty: (culled pixels before it + 1) tests
plus one set-up.  In a multi-frame run it scans frame f once the SCU has
started it and it has finished frame f - 1.

With several ray pipelines (``pvm.count``) one RDP deals its rays to their
FIFOs in turn, or each pipeline has an RDP of its own that tests only its
share of the pixels (``dse.machine.lanes``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .timing import MachineTiming, UnitTiming
from .unit import Unit

__all__ = ["Rdp", "RdpFrame", "RayLog"]


@dataclass(frozen=True)
class RdpFrame:
    """What one RDP does in one frame: its rays' gaps, the output (lane) of each, the
    pixels it tests after its last ray, each ray's index in the run, and the span set-ups
    (ps) before each ray and after the last."""
    gaps: list
    outs: list
    trailing: int
    index: list
    extra: list = None        # per ray: span set-up ps just before it (dse.machine.raycost)
    trailing_ps: int = 0      # span set-ups after the last ray


class RayLog:
    """Per ray of the run (in scan order, frames back to back): when its RDP test began
    and when it entered the FIFO to its PVM."""

    def __init__(self, rays: int) -> None:
        self.dispatch_ps = [0] * rays
        self.sent_ps = [0] * rays


class Rdp(Unit):
    """Source of the ray pipeline(s)."""

    name = "rdp"

    def __init__(self, env, timing: UnitTiming, machine: MachineTiming,
                 frames: tuple[RdpFrame, ...], signals, log: RayLog,
                 empty_frames: tuple[bool, ...], n_rdps: int = 1) -> None:
        super().__init__(env, timing)
        self.test_ps = machine.rdp_test_ps
        self.setup_ps = machine.rdp_setup_ps
        self.frames = frames               # one per frame
        self.signals = signals
        self.log = log
        self.empty = empty_frames          # frames in which no RDP dispatches a ray
        self.n_rdps = n_rdps
        self.outs = []
        self.done_ps = 0

    def connect(self, inp, out) -> None:
        """``out``: the FIFO to the PVM, or a list of one FIFO per lane it feeds."""
        self.inp = inp
        self.outs = list(out) if isinstance(out, (list, tuple)) else [out]
        self.out = self.outs[0] if self.outs else None

    @property
    def dispatch_ps(self) -> list[int]:
        """When each ray's own test began, for every ray of the run (all RDPs)."""
        return self.log.dispatch_ps

    @property
    def sent_ps(self) -> list[int]:
        """When each ray entered the FIFO to its PVM, for every ray of the run."""
        return self.log.sent_ps

    def run(self):
        """The RDP's process: per frame, after the SCU's start, test each pixel in scan
        order (a run of culled pixels is one wait, not one event a pixel), set up each
        ray that meets the volume and put it in the FIFO to its pipeline's PVM."""
        self._check_connected(False, True)
        env = self.env
        sig = self.signals
        outs = self.outs
        puts = [o.store.put for o in outs]
        timeout = env.timeout
        test, setup = self.test_ps, self.setup_ps
        starts, sent = self.log.dispatch_ps, self.log.sent_ps
        for f, fr in enumerate(self.frames):
            yield sig.start[f]
            if self.empty[f]:
                # No ray of this frame will read the volume.
                sig.count_down("read_done", f, self.n_rdps)
            extra = fr.extra if fr.extra is not None else [0] * len(fr.gaps)
            work = test + setup
            now = env.now
            for gap, o, g, ex in zip(fr.gaps, fr.outs, fr.index, extra):
                # Culled pixels before this ray: their tests (or the span set-ups since
                # the last ray), then this ray's own test and set-up.
                lead = (gap - 1) * test + ex
                if lead:
                    yield timeout(lead)
                    now += lead            # (a timeout ends exactly when due)
                t_start = now
                starts[g] = t_start
                if work:
                    yield timeout(work)
                self.busy_ps += lead + work
                self.rays += 1
                t0 = t_start + work
                yield puts[o](t_start)
                now = env.now
                sent[g] = now
                self.blocked_ps += now - t0
                out = outs[o]
                out.put_sum += now
                n = len(out.store.items)
                if n > out.max_len:
                    out.max_len = n
            tail = fr.trailing * test + fr.trailing_ps
            if tail:
                yield timeout(tail)
                self.busy_ps += tail
            sig.count_down("scan_end", f, self.n_rdps)
        self.done_ps = env.now


def rdp_frames(plans, offsets, rdps: int, extras=None) -> list[tuple[RdpFrame, ...]]:
    """Per RDP, its RdpFrame of every frame (from each frame's LanePlan; ``extras``: per
    frame, dse.machine.raycost.rdp_extra_by_rdp of its stream)."""
    out = []
    for r in range(rdps):
        frames = []
        for f, (plan, off) in enumerate(zip(plans, offsets)):
            ex, tail = (None, 0)
            idx = plan.rdp_rays(r) if rdps > 1 else np.arange(plan.lane.shape[0])
            if extras:
                ex, tail = extras[f][0][idx].tolist(), int(extras[f][1][r])
            lanes = plan.lane[idx]
            # One RDP feeds every lane (output = lane); an RDP per lane has one output.
            outs = lanes.tolist() if rdps == 1 else [0] * idx.size
            frames.append(RdpFrame(gaps=plan.gaps[idx].tolist(), outs=outs,
                                   trailing=int(plan.trailing[r]),
                                   index=(idx + off).tolist(), extra=ex, trailing_ps=tail))
        out.append(tuple(frames))
    return out
