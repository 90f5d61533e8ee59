"""The hold of a unit that takes one ray and works on it for a number of clocks (the PVM's
reads, the LUT's passes): its handshake, its ray register, and the ray each clock works on.

The ray is taken in the clock its first step is issued (from the input, combinationally)
and held for the steps after; the next ray is taken in the clock the result leaves (the
model's blocking after service), so a unit of S steps takes a ray every S clocks when
nothing waits on it.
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
    """
    busy: object
    ph: object
    issue: object
    held: object
    src: object
    step: object


def hold_ray(m, inp, out, steps: int, layout, name: str) -> Hold:
    """The hold between stream ``inp`` and stream ``out`` (Amaranth stream interfaces of
    module ``m``) for a unit of ``steps`` clocks a ray; ``layout``: the ray's data layout,
    ``name``: its register's.  Drives ``inp.ready`` and ``out.valid``."""
    busy = Signal()
    ph = Signal(range(max(steps, 2)))
    last = ph == steps - 1
    ready = ~busy | (last & out.ready)
    accept = inp.valid & ready
    m.d.comb += [inp.ready.eq(ready), out.valid.eq(busy & last)]
    held = Signal(layout, name=name)
    with m.If(accept):
        m.d.sync += [held.eq(inp.payload), busy.eq(1), ph.eq(0)]
    with m.Elif(busy & ~last):
        m.d.sync += ph.eq(ph + 1)
    with m.Elif(busy & last & out.ready):
        m.d.sync += busy.eq(0)
    src = layout(Mux(accept, inp.payload.as_value(), held.as_value()))
    return Hold(busy=busy, ph=ph, issue=accept | (busy & ~last), held=held, src=src,
                step=Mux(accept, 0, ph + 1))
