"""A FIFO of ``depth`` entries between two units, with the event model's timing.

The model's FIFO takes no time: a ray put into an empty FIFO can be taken by the next
unit at the same instant, and a full FIFO takes a ray at the instant the next unit takes
its oldest (docs/machine-model.md).  In clocked logic that is a first-word-fall-through
FIFO with a bypass (an empty FIFO offers its input on its output in the same cycle) and a
ready that passes through when full (``i.ready = not full or o.ready``).  The price is
combinational paths through the FIFOs (valid forward, ready backward), which the
measured Fmax includes.

Storage: ``depth`` registers up to :data:`BRAM_MIN_DEPTH` - 1 entries; deeper FIFOs keep
their entries in a block RAM (a synchronous-read memory; Yosys maps it to ECP5 DP16KD
blocks) behind two registers that hold the oldest entries, with the same ports, the same
handshakes and the same timing clock for clock: the memory's entries are read one clock
ahead (a read issued in a clock is in the registers' place the next), so the oldest
entry is always in a register or on the memory's output and a ray still passes in zero
time.  The threshold: such a FIFO needs its two registers anyway, and a DP16KD holds
18 kbit however few entries it keeps (a wide payload takes several side by side: the
samples of n = 32 planes, 290 bits, take 9), while the twin at n = 32 already uses 162 of
the LFE5U-85F's 208 blocks for its banks and tables; at 4 entries or fewer registers
cost less than the two registers, the memory and its pointers.
"""

from __future__ import annotations

from amaranth import Array, Module, Mux, Shape, Signal, Value
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

__all__ = ["Fifo", "BRAM_MIN_DEPTH"]

#: The shallowest FIFO kept in block RAM (the module docstring says why).
BRAM_MIN_DEPTH = 5


class Fifo(wiring.Component):
    """A FIFO of ``depth`` entries of ``shape`` (a data layout): stream ports ``i`` (in)
    and ``o`` (out).  ``storage``: ``"auto"`` (block RAM from :data:`BRAM_MIN_DEPTH`
    entries, registers below), ``"registers"`` or ``"bram"`` (at least 2 entries).
    Raises ValueError for a depth below 1 or an unknown storage."""

    def __init__(self, shape, depth: int, storage: str = "auto") -> None:
        if depth < 1:
            raise ValueError("a FIFO holds at least one ray")
        if storage not in ("auto", "registers", "bram") or (storage == "bram" and depth < 2):
            raise ValueError(f"storage must be auto, registers or bram (2 entries or more), "
                             f"not {storage!r} at depth {depth}")
        self.shape = shape
        self.depth = depth
        self.bram = storage == "bram" or (storage == "auto" and depth >= BRAM_MIN_DEPTH)
        super().__init__({"i": In(stream.Signature(shape)), "o": Out(stream.Signature(shape))})

    def elaborate(self, platform):
        """The ring of ``depth`` slot registers, its head, tail and count, and the bypass
        (an empty FIFO passes its input through in the same clock); in block RAM,
        :meth:`_bram`."""
        if self.bram:
            return self._bram()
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

    def _bram(self):
        """The block-RAM FIFO: the queue is (registers r0, r1: ``nreg`` entries), (the
        memory's output: one entry when a read was issued last clock, ``inflight``), (the
        memory ring: ``nmem`` entries), oldest first; a ray enters the registers when the
        ring is empty and they have room, the ring otherwise; a read is issued whenever the
        ring holds an entry and the registers will not be full, so while the ring holds
        entries the oldest is in r0 or on the memory's output."""
        m = Module()
        D = self.depth
        width = Shape.cast(self.shape).width
        mem = memory.Memory(shape=width, depth=D, init=[], attrs={"ram_style": "block"})
        m.submodules.mem = mem
        wp, rp = mem.write_port(), mem.read_port()
        r0, r1 = Signal(width), Signal(width)
        nreg, inflight = Signal(range(3)), Signal()
        nmem, head, tail = Signal(range(D + 1)), Signal(range(D)), Signal(range(D))
        inp = Value.cast(self.i.payload)
        count = nreg + inflight + nmem
        empty = count == 0
        m.d.comb += [
            self.o.valid.eq(~empty | self.i.valid),
            self.o.payload.eq(Mux(empty, inp, Mux(nreg != 0, r0, rp.data))),
            self.i.ready.eq((count != D) | self.o.ready),
        ]
        rd = self.o.valid & self.o.ready
        wr = self.i.valid & self.i.ready
        pop = rd & ~empty
        store = wr & ~(empty & rd)                       # not the bypass
        pop_reg = pop & (nreg != 0)
        kept = Signal(range(3))                          # registers left after the pop
        move = Signal()                                  # the memory's output enters them
        m.d.comb += [kept.eq(nreg - pop_reg), move.eq(inflight & ~(pop & (nreg == 0)))]
        to_reg = store & (nmem == 0) & (kept + move < 2)
        to_mem = store & ~to_reg
        n_next = kept + move + to_reg
        issue = (nmem != 0) & (n_next < 2)
        # The registers after this clock: the kept ones, then the memory's output, then
        # the input (as many as there are).
        e0 = Mux(pop_reg, r1, r0)
        after_kept = Mux(move, rp.data, inp)
        m.d.sync += [
            r0.eq(Mux(kept != 0, e0, after_kept)),
            r1.eq(Mux(kept == 2, r1, Mux(kept == 1, after_kept, inp))),
            nreg.eq(n_next), inflight.eq(issue), nmem.eq(nmem - issue + to_mem),
        ]
        m.d.comb += [wp.addr.eq(tail), wp.data.eq(inp), wp.en.eq(to_mem),
                     rp.addr.eq(head), rp.en.eq(issue)]
        with m.If(to_mem):
            m.d.sync += tail.eq(Mux(tail == D - 1, 0, tail + 1))
        with m.If(issue):
            m.d.sync += head.eq(Mux(head == D - 1, 0, head + 1))
        return m
