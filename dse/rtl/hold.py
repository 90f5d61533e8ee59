"""The hold of a unit that takes one ray and works on it for a number of steps (the PVM's
reads, the LUT's passes): its handshake, its ray register, the ray each step works on,
and its state for the unit's counters.

A step lasts ``wait`` clocks (the bank controller's wait states: a memory cycle of
``wait`` clocks); its address is issued in the step's first clock and its data stays on
the memory's output until the next step is issued.  The ray is taken in the clock its
first step is issued (from the input, combinationally) and held for the steps after;
the result leaves ``steps`` x ``wait`` clocks after the take, and the next ray is taken
in the clock the result leaves (the model's blocking after service), so a unit takes a
ray every ``steps`` x ``wait`` clocks when nothing waits on it.
"""

from __future__ import annotations

from dataclasses import dataclass

from amaranth import Mux, Signal

__all__ = ["Hold", "hold_ray"]


@dataclass(frozen=True)
class Hold:
    """The hold's signals.

    busy:   a ray is held;  ph: the step whose data is on the unit's outputs
    issue:  a step is issued this clock (the first when a ray is taken, the others while
            busy)
    held:   the ray register;  src: the ray the step issued this clock belongs to
    step:   the step issued this clock (0 when a ray is taken, else ph + 1)
    take:   a ray is taken this clock;  blocked: the result waits for room this clock
    """
    busy: object
    ph: object
    issue: object
    held: object
    src: object
    step: object
    take: object
    blocked: object


def hold_ray(m, inp, out, steps: int, layout, name: str, wait: int = 1) -> Hold:
    """The hold between stream ``inp`` and stream ``out`` (Amaranth stream interfaces of
    module ``m``) for a unit of ``steps`` steps of ``wait`` clocks a ray; ``layout``: the
    ray's data layout, ``name``: its register's.  Drives ``inp.ready`` and
    ``out.valid``."""
    busy = Signal()
    ph = Signal(range(max(steps, 2)))
    last = ph == steps - 1
    if wait > 1:
        w = Signal(range(wait + 1), name=f"{name}_wait")      # clocks since the issue
        step_done = w == wait
    else:
        w, step_done = None, True
    final = last & step_done
    ready = ~busy | (final & out.ready)
    accept = inp.valid & ready
    m.d.comb += [inp.ready.eq(ready), out.valid.eq(busy & final)]
    held = Signal(layout, name=name)
    more = busy & ~last & step_done
    with m.If(accept):
        m.d.sync += [held.eq(inp.payload), busy.eq(1), ph.eq(0)]
    with m.Elif(more):
        m.d.sync += ph.eq(ph + 1)
    with m.Elif(busy & final & out.ready):
        m.d.sync += busy.eq(0)
    if w is not None:
        with m.If(accept | more):
            m.d.sync += w.eq(1)
        with m.Elif(busy & ~step_done):
            m.d.sync += w.eq(w + 1)
    src = layout(Mux(accept, inp.payload.as_value(), held.as_value()))
    return Hold(busy=busy, ph=ph, issue=accept | more, held=held, src=src,
                step=Mux(accept, 0, ph + 1), take=accept,
                blocked=busy & final & ~out.ready)
