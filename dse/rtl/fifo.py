"""A FIFO of ``depth`` entries between two units, with the event model's timing.

The model's FIFO takes no time: a ray put into an empty FIFO can be taken by the next
unit at the same instant, and a full FIFO takes a ray at the instant the next unit takes
its oldest (docs/machine-model.md).  In clocked logic that is a first-word-fall-through
FIFO with a bypass (an empty FIFO offers its input on its output in the same cycle) and a
ready that passes through when full (``i.ready = not full or o.ready``).  The price is
combinational paths through the FIFOs (valid forward, ready backward), which the
measured Fmax includes.  Storage: ``depth`` registers.
"""

from __future__ import annotations

from amaranth import Array, Module, Mux, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

__all__ = ["Fifo"]


class Fifo(wiring.Component):
    """A FIFO of ``depth`` entries of ``shape`` (a data layout): stream ports ``i`` (in)
    and ``o`` (out).  Raises ValueError for a depth below 1."""

    def __init__(self, shape, depth: int) -> None:
        if depth < 1:
            raise ValueError("a FIFO holds at least one ray")
        self.shape = shape
        self.depth = depth
        super().__init__({"i": In(stream.Signature(shape)), "o": Out(stream.Signature(shape))})

    def elaborate(self, platform):
        """The ring of ``depth`` slot registers, its head, tail and count, and the bypass
        (an empty FIFO passes its input through in the same clock)."""
        m = Module()
        D = self.depth
        slots = Array(Signal(self.shape, name=f"slot{k}") for k in range(D))
        head = Signal(range(D))
        tail = Signal(range(D))
        count = Signal(range(D + 1))
        empty = count == 0
        m.d.comb += [
            self.o.valid.eq(~empty | self.i.valid),
            self.o.payload.eq(Mux(empty, self.i.payload, slots[head])),
            self.i.ready.eq((count != D) | self.o.ready),
        ]
        rd = self.o.valid & self.o.ready
        wr = self.i.valid & self.i.ready
        bypass = empty & rd & wr
        store = Signal()
        pop = Signal()
        m.d.comb += [store.eq(wr & ~bypass), pop.eq(rd & ~empty)]
        with m.If(store):
            m.d.sync += slots[tail].eq(self.i.payload)
            m.d.sync += tail.eq(Mux(tail == D - 1, 0, tail + 1))
        with m.If(pop):
            m.d.sync += head.eq(Mux(head == D - 1, 0, head + 1))
        with m.If(store & ~pop):
            m.d.sync += count.eq(count + 1)
        with m.Elif(pop & ~store):
            m.d.sync += count.eq(count - 1)
        return m
