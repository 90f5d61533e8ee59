"""The c/alpha LUTs: one per plane stream, each with a bank per Delta-d table.

Entry (table, value) holds the VCP words of K (three channels) and alpha' that the
emulator's tables give (``params.lut_words``).  The LUT is a synchronous memory read at
address table * 256 + value, taken in the clock the address is presented, so a ray spends
one clock here and the next may be taken as this one leaves (one register: the model's
LUT with latency = interval = 1 clock).  A sample behind the eye becomes the identity
leaf (K = 0, alpha = 1), as the emulator skips it.  The tables start filled (the
simulation) and have a write port for the SCU (``load_*``).
"""

from __future__ import annotations

from amaranth import Module, Mux, Signal, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

from .layouts import leaves_layout, samples_layout

__all__ = ["Lut", "pack_entry"]


def pack_entry(k0: int, k1: int, k2: int, a: int, bits: int) -> int:
    return k0 | (k1 << bits) | (k2 << (2 * bits)) | (a << (3 * bits))


class Lut(wiring.Component):
    def __init__(self, p) -> None:
        self.p = p
        super().__init__({"i": In(stream.Signature(samples_layout(p))),
                          "o": Out(stream.Signature(leaves_layout(p))),
                          # The SCU's write port: table load_sel.
                          "load_en": In(1), "load_sel": In(range(max(p.n, 2))),
                          "load_addr": In(range(256 * p.delta_levels)),
                          "load_data": In(4 * p.bits)})

    def elaborate(self, platform):
        p = self.p
        m = Module()
        b = p.bits
        inp, out = self.i, self.o
        valid = Signal()
        ready = ~valid | out.ready
        accept = inp.valid & ready
        m.d.comb += [inp.ready.eq(ready), out.valid.eq(valid)]
        with m.If(accept):
            m.d.sync += valid.eq(1)
        with m.Elif(out.ready):
            m.d.sync += valid.eq(0)
        front = Signal(p.n)
        with m.If(accept):
            m.d.sync += [front.eq(inp.payload.front), out.payload.pixel.eq(inp.payload.pixel),
                         out.payload.sign.eq(inp.payload.sign)]
        init = [pack_entry(*[int(x) for x in p.lut[lv, v]], b)
                for lv in range(p.delta_levels) for v in range(256)]
        for j in range(p.n):
            mem = memory.Memory(shape=unsigned(4 * b), depth=len(init), init=init)
            m.submodules[f"table{j}"] = mem
            rp = mem.read_port()
            wp = mem.write_port()
            m.d.comb += [wp.addr.eq(self.load_addr), wp.data.eq(self.load_data),
                         wp.en.eq(self.load_en & (self.load_sel == j))]
            addr = inp.payload.v[j] if p.delta_levels == 1 else \
                inp.payload.level * 256 + inp.payload.v[j]
            m.d.comb += [rp.addr.eq(addr), rp.en.eq(accept)]
            leaf = out.payload.leaf[j]
            word = rp.data
            m.d.comb += [
                leaf.k0.eq(Mux(front[j], word[0:b], 0)),
                leaf.k1.eq(Mux(front[j], word[b:2 * b], 0)),
                leaf.k2.eq(Mux(front[j], word[2 * b:3 * b], 0)),
                leaf.a.eq(Mux(front[j], word[3 * b:4 * b], p.scale)),
            ]
        return m
