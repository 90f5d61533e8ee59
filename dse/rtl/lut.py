"""The c/alpha LUTs: one per VMU node, each with a bank per Delta-d table.

Entry (table, value) holds the VCP words of K (three channels) and alpha', computed here
from the scene's transfer function (:func:`lut_contents`, the twin's own code: the
emulator's tables are not read, so an error in either shows as an image difference).  A table is a synchronous memory read at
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

import math

from amaranth import Module, Mux, Signal, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

from .hold import hold_ray
from .layouts import leaves_layout, samples_layout

__all__ = ["Lut", "pack_entry", "lut_tables", "lut_contents"]


def pack_entry(k0: int, k1: int, k2: int, a: int, bits: int) -> int:
    """One table word: K0, K1, K2 and alpha' (``bits``-bit words) packed low to high."""
    return k0 | (k1 << bits) | (k2 << (2 * bits)) | (a << (3 * bits))


def _piecewise(points, v: int, col: int) -> float:
    """Column ``col`` of the control ``points`` ((value, ...) rows, increasing value) joined
    linearly at the integer voxel value ``v`` and held beyond the end points (the
    conventions of docs/renderer.md: slope (f1 - f0) / (x1 - x0), times v - x0, plus f0)."""
    if v <= points[0][0]:
        return float(points[0][col])
    if v >= points[-1][0]:
        return float(points[-1][col])
    j = max(i for i in range(len(points)) if points[i][0] <= v)
    (x0, f0), (x1, f1) = (points[j][0], points[j][col]), (points[j + 1][0], points[j + 1][col])
    if v == x0:
        return float(f0)
    return (float(f1) - float(f0)) / (float(x1) - float(x0)) * (v - float(x0)) + float(f0)


def _word(x: float, bits: int) -> int:
    """``x`` as the nearest ``bits``-bit word k (the value k / (2^b - 1)), halves up,
    saturated to 0 ... 2^b - 1."""
    s = (1 << bits) - 1
    return min(max(math.floor(x * s + 0.5), 0), s)


def lut_contents(transfer, delta_d_levels: int, lut_bits: int, vcp_bits: int) -> list:
    """The twin's c/alpha tables from a transfer function (``transfer``: the scene's
    ``transfer`` section, value model) for ``delta_d_levels`` tables: ``[table][value]`` =
    (K0, K1, K2, alpha') as ``vcp_bits``-bit VCP words.  Table k is made for
    Delta-d = 1 + (sqrt 3 - 1)(k + 1/2) / L, the centre of its bin; alpha = 1 - opacity
    (piecewise linear), alpha' = alpha^Delta-d, K = c (1 - alpha') (translucent) or
    c Delta-d (premultiplied); each rounded to a ``lut_bits``-bit LUT word w (halves up,
    saturated), which enters the VCP as round(w (2^v - 1) / (2^l - 1)), exact in integers
    (2^l - 1 is odd, so there are no ties)."""
    L = int(delta_d_levels)
    sl, sv = (1 << lut_bits) - 1, (1 << vcp_bits) - 1
    color, opacity = list(transfer.color), list(transfer.opacity)
    premult = transfer.k_mode == "premultiplied"

    def vcp(w: int) -> int:
        return (2 * w * sv + sl) // (2 * sl)

    tables = []
    for k in range(L):
        dd = 1.0 + (math.sqrt(3.0) - 1.0) * (k + 0.5) / L
        rows = []
        for v in range(256):
            a = (1.0 - _piecewise(opacity, v, 1)) ** dd
            fac = dd if premult else 1.0 - a
            ks = [vcp(_word(_piecewise(color, v, c) * fac, lut_bits)) for c in (1, 2, 3)]
            rows.append((*ks, vcp(_word(a, lut_bits))))
        tables.append(rows)
    return tables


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
