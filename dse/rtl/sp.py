"""The SP: stores each pixel's K in the screen memory, one pixel a clock.

The pixel is taken into a register and written in the next clock (the model's SP with
``sp.pixel_ns`` = 1 clock); the SP is always ready.  ``store`` is high in the clock a
pixel is written.  A read port (``rd_addr`` / ``rd_data``) lets the host fetch the frame
(it also keeps synthesis from removing the machine).
"""

from __future__ import annotations

from amaranth import Cat, Module, Signal, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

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
                          "rd_data": Out(3 * p.bits)})
        self.screen = memory.Memory(shape=unsigned(3 * p.bits), depth=pixels, init=[])

    def elaborate(self, platform):
        """The pixel register and the screen memory's write and read ports."""
        p = self.p
        m = Module()
        inp = self.i
        m.d.comb += inp.ready.eq(1)
        valid = Signal()
        addr = Signal(inp.payload.pixel.shape())
        rgb = Signal(3 * p.bits)
        m.d.sync += valid.eq(inp.valid)
        with m.If(inp.valid):
            m.d.sync += [addr.eq(inp.payload.pixel),
                         rgb.eq(Cat(inp.payload.k0, inp.payload.k1, inp.payload.k2))]
        m.submodules.screen = mem = self.screen
        wp = mem.write_port()
        rp = mem.read_port()
        m.d.comb += [wp.addr.eq(addr), wp.data.eq(rgb), wp.en.eq(valid), self.store.eq(valid),
                     rp.addr.eq(self.rd_addr), self.rd_data.eq(rp.data)]
        return m
