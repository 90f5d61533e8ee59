"""The c/alpha LUTs: one per VMU node, each with a bank per Delta-d table.

Entry (table, value) holds the VCP words of K (three channels) and alpha' that the
emulator's tables give (``params.lut_words``).  A table is a synchronous memory read at
address table * 256 + value; the ray is taken in the clock its first addresses are
presented.  With one node per plane a ray spends one clock here and the next may be taken
as this one leaves (the model's LUT: latency = interval = 1 clock).  With folded nodes
(P = ceil(n / nodes) passes) each node's table looks up its P values in turn, one pass a
clock: interval and latency P (the model's p x I_lut and (p - 1) I_lut + latency).  A
sample behind the eye becomes the identity leaf (K = 0, alpha = 1), as the emulator skips
it.  The tables start filled (the simulation) and have a write port for the SCU
(``load_*``).
"""

from __future__ import annotations

from amaranth import Module, Mux, Signal, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

from .hold import hold_ray
from .layouts import leaves_layout, samples_layout

__all__ = ["Lut", "pack_entry", "lut_tables"]


def pack_entry(k0: int, k1: int, k2: int, a: int, bits: int) -> int:
    """One table word: K0, K1, K2 and alpha' (``bits``-bit words) packed low to high."""
    return k0 | (k1 << bits) | (k2 << (2 * bits)) | (a << (3 * bits))


def lut_tables(p) -> int:
    """The number of tables of the twin ``p``: one per node (one per plane when every
    plane has its node)."""
    return p.nodes if p.passes > 1 else p.n


class Lut(wiring.Component):
    """The LUTs of the twin ``p`` (``params.RtlParams``): stream ports ``i`` (the PVM's
    samples) and ``o`` (the leaves), and the SCU's table write port ``load_*``."""

    def __init__(self, p) -> None:
        self.p = p
        super().__init__({"i": In(stream.Signature(samples_layout(p))),
                          "o": Out(stream.Signature(leaves_layout(p))),
                          # The SCU's write port: table load_sel.
                          "load_en": In(1), "load_sel": In(range(max(lut_tables(p), 2))),
                          "load_addr": In(range(256 * p.delta_levels)),
                          "load_data": In(4 * p.bits)})

    def elaborate(self, platform):
        """The hold (one ray, P passes), one table memory per node read at table * 256 +
        value, the collected words of passes 0 ... P-2, and the leaves (identity behind
        the eye)."""
        p = self.p
        m = Module()
        b, P, n = p.bits, p.passes, p.n
        K = lut_tables(p)
        out = self.o
        hold = hold_ray(m, self.i, out, P, samples_layout(p), "held")
        busy, ph, held, src = hold.busy, hold.ph, hold.held, hold.src
        pass_no, issue = hold.step, hold.issue
        init = [pack_entry(*[int(x) for x in p.lut[lv, v]], b)
                for lv in range(p.delta_levels) for v in range(256)]
        words = []
        for k in range(K):
            mem = memory.Memory(shape=unsigned(4 * b), depth=len(init), init=init)
            m.submodules[f"table{k}"] = mem
            rp = mem.read_port()
            wp = mem.write_port()
            v = src.v.as_value().word_select(pass_no * K + k, 8) if P > 1 else src.v[k]
            addr = v if p.delta_levels == 1 else src.level * 256 + v
            m.d.comb += [rp.addr.eq(addr), rp.en.eq(issue),
                         wp.addr.eq(self.load_addr), wp.data.eq(self.load_data),
                         wp.en.eq(self.load_en & (self.load_sel == k))]
            words.append(rp.data)
        coll = [[Signal(4 * b, name=f"cw{k}_{j}") for j in range(P - 1)] for k in range(K)]
        for j in range(P - 1):
            with m.If(busy & (ph == j)):
                for k in range(K):
                    m.d.sync += coll[k][j].eq(words[k])
        for i in range(n):
            k, j = i % K, i // K
            word = words[k] if j == P - 1 else coll[k][j]
            leaf = out.payload.leaf[i]
            f = held.front[i]
            m.d.comb += [
                leaf.k0.eq(Mux(f, word[0:b], 0)), leaf.k1.eq(Mux(f, word[b:2 * b], 0)),
                leaf.k2.eq(Mux(f, word[2 * b:3 * b], 0)), leaf.a.eq(Mux(f, word[3 * b:], p.scale)),
            ]
        m.d.comb += [out.payload.pixel.eq(held.pixel), out.payload.sign.eq(held.sign)]
        return m
