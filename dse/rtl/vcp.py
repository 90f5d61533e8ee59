"""The VCP: a binary tree of compositing nodes over the n leaves, pipelined in depth.

The leaves are padded to 2^levels with identity leaves (K = 0, alpha = 1) and, for a ray
going down its axis (sign -), taken in reverse plane order (the emulator's tree order:
leaf position p holds plane p going up, plane 2^levels - 1 - p going down), so every node
composites its left (near) child over its right (far) one:

    K = min(1, K_l + alpha_l K_r),   alpha = alpha_l alpha_r

on b-bit words k / (2^b - 1), each product rounded to the nearest word by
round(x / (2^b - 1)) = (t + (t >> b)) >> b, t = x + 2^(b-1) (exact for every product of
two words: ``params.round_div``, checked exhaustively up to 10 bits, the widest word the twin builds).  Each level has
``vcp.node_pipeline_stages`` register stages; the stages are elastic (a stage loads when
it is empty or its ray moves on), so a ray takes levels x stages clocks and the tree
takes a ray a clock: the model's pipelined VCP (interval 1 clock, latency levels x stages,
capacity levels x stages).
"""

from __future__ import annotations

from amaranth import Module, Mux, Signal, unsigned
from amaranth.lib import data, stream, wiring
from amaranth.lib.wiring import In, Out

from .layouts import leaf_layout, leaves_layout, pixel_layout

__all__ = ["Vcp", "vcp_latency_cycles"]


def vcp_latency_cycles(p) -> int:
    return p.levels * p.vcp_stages


class Vcp(wiring.Component):
    def __init__(self, p) -> None:
        self.p = p
        super().__init__({"i": In(stream.Signature(leaves_layout(p))),
                          "o": Out(stream.Signature(pixel_layout(p)))})

    def _node(self, left, right):
        """(K0, K1, K2, alpha) of left composited over right (combinational)."""
        p = self.p
        b, s = p.bits, p.scale

        def rnd(x):
            t = x + (1 << (b - 1))
            return ((t + (t >> b)) >> b)[:b + 1]

        ks = []
        for ch in ("k0", "k1", "k2"):
            k = getattr(left, ch) + rnd(left.a * getattr(right, ch))
            ks.append(Mux(k > s, s, k)[:b])
        return ks + [rnd(left.a * right.a)[:b]]

    def elaborate(self, platform):
        p = self.p
        m = Module()
        inp, out = self.i, self.o
        N, levels, S = p.leaves, p.levels, p.vcp_stages
        ll = leaf_layout(p)
        # Leaf positions: plane p going up, plane N-1-p going down; padding is identity.
        ident = ll.const({"k0": 0, "k1": 0, "k2": 0, "a": p.scale})

        def plane(i):
            return inp.payload.leaf[i].as_value() if i < p.n else ident.as_value()

        cur = [ll(Mux(inp.payload.sign, plane(q), plane(N - 1 - q))) for q in range(N)]
        pix = inp.payload.pixel
        valid_in = inp.valid
        stages = []
        width = N
        for lv in range(levels):
            width //= 2
            for st in range(S):
                if st == 0:
                    nodes = []
                    for j in range(width):
                        k0, k1, k2, a = self._node(cur[2 * j], cur[2 * j + 1])
                        nodes.append((k0, k1, k2, a))
                else:
                    nodes = [(c.k0, c.k1, c.k2, c.a) for c in cur]
                regs = [Signal(ll, name=f"l{lv}s{st}n{j}") for j in range(width)]
                pix_r = Signal(pix.shape(), name=f"pix_l{lv}s{st}")
                valid = Signal(name=f"v_l{lv}s{st}")
                stages.append((valid, regs, nodes, pix_r, pix, valid_in))
                cur, pix, valid_in = regs, pix_r, valid
        # Elastic handshake: stage s loads when it is empty or its ray moves on.
        ready_next = out.ready
        readies = []
        for valid, *_ in reversed(stages):
            r = ~valid | ready_next
            readies.append(r)
            ready_next = r
        readies.reverse()
        m.d.comb += inp.ready.eq(readies[0] if stages else out.ready)
        for (valid, regs, nodes, pix_r, pix_src, valid_src), r in zip(stages, readies):
            with m.If(r):
                m.d.sync += [valid.eq(valid_src), pix_r.eq(pix_src)]
                for reg, (k0, k1, k2, a) in zip(regs, nodes):
                    m.d.sync += [reg.k0.eq(k0), reg.k1.eq(k1), reg.k2.eq(k2), reg.a.eq(a)]
        root = cur[0]
        m.d.comb += [out.valid.eq(valid_in), out.payload.pixel.eq(pix),
                     out.payload.k0.eq(root.k0), out.payload.k1.eq(root.k1),
                     out.payload.k2.eq(root.k2)]
        return m
