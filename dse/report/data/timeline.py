"""Per-ray, per-unit times of the event model, for a pipeline Gantt chart.

The machine model keeps only totals per unit.  To see each ray, the event
model is run on a *tracing kernel*: ``dse.sim`` with a Store that logs the
time of every completed put and get.  FIFOs keep their order, so the k-th
put into a FIFO and the k-th get from it are ray k: a ray enters unit u when
it is taken from u's input FIFO and leaves when it is stored in u's output
FIFO.  The RDP's own start (its pixel test) and the SP's completion come
from the units' own records.  Nothing in ``dse.machine`` is changed, and the
traced run gives the same timeline as a plain one (tested).

Causality keeps this cheap: a ray's times depend only on the rays before it,
so the first ``k`` rays of a frame are simulated exactly by running the
first ``k`` rays alone.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from types import SimpleNamespace

import numpy as np

from ...machine.assemble import run_event
from ...machine.raystream import RayStream
from ...machine.timing import UNIT_ORDER, MachineTiming

__all__ = ["tracing_kernel", "UnitTrace", "Window", "trace_window", "DIRECT_LIMIT",
           "GANTT_RAYS"]

#: Rays in one window of a pipeline Gantt chart.
GANTT_RAYS = 12
#: Rays simulated from the frame's start at most; a window further in is run after a warm-up.
DIRECT_LIMIT = 400_000


def tracing_kernel():
    """A module-like kernel for :func:`dse.machine.assemble.run_event`: every name of
    ``dse.sim``, with a Store that logs the time (ps) of each completed put
    (``put_ps``) and get (``get_ps``)."""
    from ... import sim

    class TracingStore(sim.Store):
        """A Store that records when each put and each get completed (ps)."""
        __slots__ = ("put_ps", "get_ps")

        def __init__(self, env, capacity=sim.Infinity) -> None:
            """A Store of ``capacity`` with empty put and get logs."""
            super().__init__(env, capacity)
            self.put_ps: list[int] = []
            self.get_ps: list[int] = []

        def put(self, item):
            """The Store's put event, logging its time once it is processed (the item is in)."""
            ev = super().put(item)
            # Called when the event is processed: the moment the item is in.
            ev.callbacks.append(lambda e: self.put_ps.append(e.env.now))
            return ev

        def get(self):
            """The Store's get event, logging its time once it is processed (the item is out)."""
            ev = super().get()
            ev.callbacks.append(lambda e: self.get_ps.append(e.env.now))
            return ev

    names = {n: getattr(sim, n) for n in sim.__all__}
    names["Store"] = TracingStore
    return SimpleNamespace(**names)


@dataclass(frozen=True)
class UnitTrace:
    """One unit's times for the rays of a window (ps, arrays of equal length):
    ``enter_ps`` when the unit takes each ray (the RDP: its own pixel test starts),
    ``leave_ps`` when the ray is in the next FIFO (the SP: the pixel is stored),
    the unit's busy time per ray ``interval_ps`` and its latency ``latency_ps``."""
    name: str
    enter_ps: np.ndarray        # the unit takes the ray (RDP: its own pixel test starts)
    leave_ps: np.ndarray        # the ray is in the next FIFO (SP: the pixel is stored)
    interval_ps: int            # busy time per ray (the unit's service)
    latency_ps: int             # time through the unit when nothing waits


@dataclass(frozen=True)
class Window:
    """The traced rays ``first`` ... ``first + count - 1`` of a frame: one
    :class:`UnitTrace` per unit (RDP first), the culled pixels the RDP tested just
    before each ray, one pixel test's time (ps), whether the rays were simulated
    from the frame's start (``exact``) or after a ``warmup`` of that many rays."""
    first: int
    count: int
    units: tuple[UnitTrace, ...]
    culled_before: np.ndarray   # culled pixels the RDP tested just before each ray
    test_ps: int                # one pixel test
    exact: bool                 # False: run after a warm-up, not from the frame's start
    warmup: int = 0


def prefix_stream(stream: RayStream, start: int, stop: int) -> RayStream:
    """Rays ``start`` ... ``stop - 1`` of ``stream`` as a stream of their own (no trailing
    pixels)."""
    gaps = np.asarray(stream.gaps[start:stop], dtype=np.int64)
    cycles = None if stream.pvm_cycles is None else np.asarray(stream.pvm_cycles[start:stop])
    return RayStream(pixels=int(gaps.sum()), gaps=gaps, trailing=0, pvm_cycles=cycles)


def trace_window(timing: MachineTiming, stream: RayStream, first: int, count: int,
                 warmup: int = 512) -> Window:
    """Trace rays ``first`` ... ``first + count - 1`` (``count`` cut at the frame's
    end) of one frame of ``stream`` on ``timing``, with the event model; returns the
    :class:`Window`.

    Exact (simulated from the frame's start) when ``first + count`` is at most
    :data:`DIRECT_LIMIT`; otherwise the rays are simulated after ``warmup`` rays
    from an empty pipeline, with no volume load (``Window.exact`` is then False)."""
    count = max(0, min(count, stream.dispatched - first))
    one = replace(timing, frames=1, reload_ps=0)
    if first + count <= DIRECT_LIMIT:
        start, exact = 0, True
    else:
        start, exact = max(0, first - warmup), False
        one = replace(one, load_ps=0)
    sub = prefix_stream(stream, start, first + count)
    run = run_event(one, sub, kernel=tracing_kernel())
    lo, hi = first - start, first - start + count
    fifos = [f.store for f in run.fifos]
    rdp, sp = run.rdp, run.units[-1]
    enter = [np.asarray(rdp.dispatch_ps[lo:hi])] + \
        [np.asarray(f.get_ps[lo:hi]) for f in fifos]
    leave = [np.asarray(f.put_ps[lo:hi]) for f in fifos] + [np.asarray(sp.done_ps[lo:hi])]
    units = tuple(UnitTrace(name, enter[i], leave[i], one.unit(name).interval_ps,
                            one.unit(name).latency_ps) for i, name in enumerate(UNIT_ORDER))
    culled = np.asarray(sub.gaps[lo:hi], dtype=np.int64) - 1
    return Window(first=first, count=count, units=units, culled_before=culled,
                  test_ps=one.rdp_test_ps, exact=exact, warmup=first - start)
