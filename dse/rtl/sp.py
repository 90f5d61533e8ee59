"""The SP: stores each pixel's K in the screen memory, ``sp.pixel_ns`` = K clocks a pixel.

A pixel is taken into a register and written K clocks later (the write in the last of
its K clocks); the SP takes the next pixel in that clock (the model's SP: busy K clocks
a pixel, never blocked).  ``store`` is high in the clock a pixel is written.  A read
port (``rd_addr`` / ``rd_data``) lets the host fetch the frame (it also keeps synthesis
from removing the machine).
"""

from __future__ import annotations

from amaranth import Cat, Module, Mux, Signal, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

from .counters import activity
from .layouts import pixel_layout

__all__ = ["Sp"]


class Sp(wiring.Component):
    """The SP of the twin ``p``: stream port ``i`` (the VCP's pixels), ``store``, and the
    host's read port ``rd_addr`` / ``rd_data`` of the screen memory ``screen``."""

    def __init__(self, p) -> None:
        self.p = p
        pixels = p.width * p.height
        super().__init__({"i": In(stream.Signature(pixel_layout(p))),
                          "store": Out(1), "rd_addr": In(range(max(pixels, 2))),
                          "rd_data": Out(3 * p.bits), "start": In(1)})
        self.screen = memory.Memory(shape=unsigned(3 * p.bits + 1), depth=pixels, init=[])
        self.act = activity("sp")

    def elaborate(self, platform):
        """The pixel register, its clock count, and the screen memory's write and read
        ports."""
        p = self.p
        K = p.clocks.sp_pixel
        m = Module()
        inp = self.i
        left = Signal(range(K + 1))          # clocks of the pixel in service still to go
        m.d.comb += inp.ready.eq(left <= 1)
        take = inp.valid & inp.ready
        addr = Signal(inp.payload.pixel.shape())
        rgb = Signal(3 * p.bits)
        with m.If(take):
            m.d.sync += [left.eq(K), addr.eq(inp.payload.pixel),
                         rgb.eq(Cat(inp.payload.k0, inp.payload.k1, inp.payload.k2))]
        with m.Elif(left != 0):
            m.d.sync += left.eq(left - 1)
        write = left == 1
        m.submodules.screen = mem = self.screen
        wp = mem.write_port()
        rp = mem.read_port()
        # Each word carries the frame's parity: a pixel not stored this frame (culled)
        # reads as background, without clearing the screen between frames.
        parity = Signal(name="frame_parity")
        with m.If(self.start):
            m.d.sync += parity.eq(~parity)
        b3 = 3 * p.bits
        m.d.comb += [wp.addr.eq(addr), wp.data.eq(Cat(rgb, parity)), wp.en.eq(write),
                     self.store.eq(write), rp.addr.eq(self.rd_addr),
                     self.rd_data.eq(Mux(rp.data[b3] == parity, rp.data[:b3], 0))]
        act = self.act
        m.d.comb += [act.busy.eq(left != 0), act.starved.eq(left == 0), act.blocked.eq(0),
                     act.take.eq(take), act.leave.eq(write)]
        return m
