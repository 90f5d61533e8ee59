"""The VCP: a binary tree of compositing nodes over the n leaves, pipelined in depth.

The leaves are padded to 2^levels with identity leaves (K = 0, alpha = 1) and, for a ray
going down its axis (sign -), taken in reverse plane order (the emulator's tree order:
leaf position p holds plane p going up, plane 2^levels - 1 - p going down), so every node
composites its left (near) child over its right (far) one:

    K = min(1, K_l + alpha_l K_r),   alpha = alpha_l alpha_r

on b-bit words k / (2^b - 1), each product rounded to the nearest word by
round(x / (2^b - 1)) = (t + (t >> b)) >> b, t = x + 2^(b-1) (exact for every product of
two words: ``params.round_div``; docs/rtl.md proves it for every b).  Each level has
``vcp.node_pipeline_stages`` = S register stages; the stages are elastic (a stage loads when
it is empty or its ray moves on), so a ray takes levels x S clocks and the tree takes a
ray a clock: the model's pipelined VCP (interval 1 clock, latency levels x S, capacity
levels x S).  S = 1: the node is combinational, its result registered.  S >= 2 cuts the
node's datapath: stage 1 registers the four products alpha_l K_r, alpha_l alpha_r (2b
bits, with K_l); stage 2 rounds and sums (S = 2) or only rounds (S >= 3: b + 1 bits); stage
3 sums and saturates; stages past 3 are delay registers behind the node (the node has no
longer path left to cut).

With folded nodes (m = vmu.nodes < n, P = ceil(n / m) passes) the tree has one leaf per
node (levels = ceil(log2 m)) and takes the ray's passes one a clock, nearest first (pass 0
first going up, pass P - 1 first going down; pass k holds planes k m ... k m + m - 1);
behind the root a pass accumulator (one more node) composites the passes near to far,
(K, A) <- (K + A K_k, A A_k) from (0, 1), rounding each step, the order of the emulator's
folded tree (docs/machine-model.md, "Folded nodes").  The accumulator's recurrence is one
clock; its remaining stages - 1 are delay registers, so a ray's latency is
(P - 1) + (levels + 1) x stages and its interval P: the model's folded VCP.
"""

from __future__ import annotations

from amaranth import Cat, Module, Mux, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from .layouts import leaf_layout, leaves_layout, pixel_layout

__all__ = ["Vcp", "vcp_latency_cycles"]


def tree_leaves(p) -> int:
    """Leaves of the tree: one per node when folded, one per plane otherwise."""
    return p.nodes if p.passes > 1 else p.n


def tree_levels(p) -> int:
    """Levels of the tree over :func:`tree_leaves` (ceil(log2))."""
    from ..machine.timing import vcp_depth
    return vcp_depth(tree_leaves(p), 2)


def vcp_latency_cycles(p) -> int:
    """Clocks from a ray's leaves in to its pixel out: levels x stages; folded,
    (P - 1) + (levels + 1) x stages (the passes, then the accumulator)."""
    if p.passes > 1:
        return (p.passes - 1) + (tree_levels(p) + 1) * p.vcp_stages
    return p.levels * p.vcp_stages


def vcp_interval_cycles(p) -> int:
    """Clocks between rays: one a pass (P; 1 without folding)."""
    return p.passes


class Vcp(wiring.Component):
    """The VCP of the twin ``p``: stream ports ``i`` (the leaves) and ``o`` (the pixel and
    its K)."""

    def __init__(self, p) -> None:
        self.p = p
        super().__init__({"i": In(stream.Signature(leaves_layout(p))),
                          "o": Out(stream.Signature(pixel_layout(p)))})

    def _rnd(self, x):
        """x / (2^b - 1) rounded to the nearest word (``params.round_div``), b + 1 bits."""
        b = self.p.bits
        t = x + (1 << (b - 1))
        return ((t + (t >> b)) >> b)[:b + 1]

    def _sum(self, kl, r):
        """A channel's K_l + round(alpha_l K_r) saturated at the word of 1."""
        s = self.p.scale
        k = kl + r
        return Mux(k > s, s, k)[:self.p.bits]

    def _node(self, left, right):
        """(K0, K1, K2, alpha) of left composited over right (combinational)."""
        ks = [self._sum(getattr(left, ch), self._rnd(left.a * getattr(right, ch)))
              for ch in ("k0", "k1", "k2")]
        return ks + [self._rnd(left.a * right.a)[:self.p.bits]]

    def _phases(self, S: int) -> list:
        """A node's datapath cut into register stages (S >= 2), as a list of phases, each
        (function of the previous stage's values, their widths): products (alpha_l K_r,
        alpha_l alpha_r, 2b bits, with K_l carried); then the rounding and the sum; with
        S >= 3 the rounding (b + 1 bits) and the sum each get their own stage.  Stages past
        the phases are delay registers behind the last."""
        b = self.p.bits
        chs = ("k0", "k1", "k2")

        def products(lr):
            left, right = lr
            return ([getattr(left, ch) for ch in chs]
                    + [left.a * getattr(right, ch) for ch in chs] + [left.a * right.a])

        def round_sum(v):
            return [self._sum(v[c], self._rnd(v[3 + c])) for c in range(3)] \
                + [self._rnd(v[6])[:b]]

        def rounding(v):
            return v[:3] + [self._rnd(x) for x in v[3:]]

        def sums(v):
            return [self._sum(v[c], v[3 + c]) for c in range(3)] + [v[6][:b]]

        if S == 2:
            return [(products, [b] * 3 + [2 * b] * 4), (round_sum, None)]
        return [(products, [b] * 3 + [2 * b] * 4), (rounding, [b] * 3 + [b + 1] * 4),
                (sums, None)]

    def elaborate(self, platform):
        """The tree over the padded leaves in tree order (:meth:`_tree`); folded nodes
        build :meth:`_folded` instead."""
        if self.p.passes > 1:
            return self._folded()
        p = self.p
        m = Module()
        inp, out = self.i, self.o
        N = p.leaves
        ll = leaf_layout(p)
        # Leaf positions: plane p going up, plane N-1-p going down; padding is identity.
        ident = ll.const({"k0": 0, "k1": 0, "k2": 0, "a": p.scale})

        def plane(i):
            return inp.payload.leaf[i].as_value() if i < p.n else ident.as_value()

        cur = [ll(Mux(inp.payload.sign, plane(q), plane(N - 1 - q))) for q in range(N)]
        root, pix, valid, _ = self._tree(m, cur, inp.payload.pixel, inp.valid, out.ready,
                                         p.vcp_stages, "l", "pix_l", ready_into=inp.ready)
        m.d.comb += [out.valid.eq(valid), out.payload.pixel.eq(pix),
                     out.payload.k0.eq(root.k0), out.payload.k1.eq(root.k1),
                     out.payload.k2.eq(root.k2)]
        return m

    def _tree(self, m, cur, tag, valid_in, ready_out, S, prefix="t", tag_prefix="tag_t",
              ready_into=None):
        """An elastic pipelined tree over ``cur`` (leaf views), S register stages a level;
        ``tag``: a value that travels with each item.  Registers are named
        ``<prefix><level>s<stage>n<node>``, ``<tag_prefix><level>s<stage>`` and
        ``v_<prefix><level>s<stage>``; ``ready_into``: a signal driven with the tree's
        ready before its registers' statements (the order of the statements, like the
        names, shapes the Verilog, and so the committed designs' verilog_sha256).
        Returns (root view, tag, valid, ready_in)."""
        ll = leaf_layout(self.p)
        stages = []
        width = len(cur)
        lv = 0
        phases = self._phases(S) if S > 1 else []
        while width > 1:
            width //= 2
            part = [(cur[2 * j], cur[2 * j + 1]) for j in range(width)]
            for st in range(S):
                split = st < len(phases) - 1        # a stage that holds a partial node
                if S == 1:
                    nodes = [tuple(self._node(*lr)) for lr in part]
                elif st < len(phases):
                    nodes = [tuple(phases[st][0](x)) for x in part]
                else:
                    nodes = [(c.k0, c.k1, c.k2, c.a) for c in cur]
                if split:
                    regs = [[Signal(w, name=f"{prefix}{lv}s{st}n{j}p{q}")
                             for q, w in enumerate(phases[st][1])] for j in range(width)]
                else:
                    regs = [Signal(ll, name=f"{prefix}{lv}s{st}n{j}") for j in range(width)]
                tag_r = Signal(len(tag), name=f"{tag_prefix}{lv}s{st}")
                valid = Signal(name=f"v_{prefix}{lv}s{st}")
                stages.append((valid, regs, nodes, tag_r, tag, valid_in, split))
                part = regs
                cur, tag, valid_in = regs, tag_r, valid
            lv += 1
        readies = _readies([s[0] for s in stages], ready_out)
        ready_in = readies[0] if stages else ready_out
        if ready_into is not None:
            m.d.comb += ready_into.eq(ready_in)
        for (valid, regs, nodes, tag_r, tag_src, valid_src, split), r in zip(stages, readies):
            with m.If(r):
                m.d.sync += [valid.eq(valid_src), tag_r.eq(tag_src)]
                for reg, vals in zip(regs, nodes):
                    if split:
                        m.d.sync += [q.eq(v) for q, v in zip(reg, vals)]
                    else:
                        k0, k1, k2, a = vals
                        m.d.sync += [reg.k0.eq(k0), reg.k1.eq(k1), reg.k2.eq(k2), reg.a.eq(a)]
        return cur[0], tag, valid_in, ready_in

    def _pass_leaves(self, src, pass_idx, ident) -> list:
        """The tree's leaves for the pass ``pass_idx`` of the ray ``src`` (a leaves view):
        leaf q holds node q's plane of that pass going up, node N-1-q's going down
        (identity where there is no such node or plane)."""
        p = self.p
        P, K = p.passes, p.nodes
        N = 1 << tree_levels(p)
        ll = leaf_layout(p)
        leaves_flat = src.leaf.as_value()
        lw = len(ident)

        def plane(i):
            return leaves_flat.word_select(i, lw) if i is not None and i < p.n else ident

        cur = []
        for q in range(N):
            opts = []
            for kp in range(P):
                up = kp * K + q if q < K else None        # going up: leaf q is node q
                dn = kp * K + (N - 1 - q) if N - 1 - q < K else None
                opts.append(Mux(src.sign, plane(up), plane(dn)))
            sel = opts[0]
            for kp in range(1, P):
                sel = Mux(pass_idx == kp, opts[kp], sel)
            cur.append(ll(sel))
        return cur

    def _folded(self):
        """The folded VCP (the module docstring): the feeder that issues a held ray's
        passes, the tree over one leaf per node, and the pass accumulator."""
        p = self.p
        m = Module()
        inp, out = self.i, self.o
        P, S = p.passes, p.vcp_stages
        ll = leaf_layout(p)
        ident = ll.const({"k0": 0, "k1": 0, "k2": 0, "a": p.scale}).as_value()
        # The feeder: holds the ray, issues one pass a clock, nearest first.
        busy = Signal()
        ph = Signal(range(P))                 # passes issued so far (of the held ray)
        held = Signal(leaves_layout(p))
        tree_ready = Signal()
        last_issue = busy & (ph == P - 1) & tree_ready
        take = inp.valid & (~busy | last_issue)
        m.d.comb += inp.ready.eq(~busy | last_issue)
        src = leaves_layout(p)(Mux(take, inp.payload.as_value(), held.as_value()))
        k_issue = Mux(take, 0, ph)            # index of the pass issued this clock (in order)
        sign = src.sign
        pass_idx = Mux(sign, k_issue, P - 1 - k_issue)
        with m.If(take):
            m.d.sync += [held.eq(inp.payload), busy.eq(1), ph.eq(1)]
            if P == 1:
                m.d.sync += busy.eq(0)
        with m.Elif(busy & tree_ready):
            with m.If(ph == P - 1):
                m.d.sync += busy.eq(0)
            with m.Else():
                m.d.sync += ph.eq(ph + 1)
        issue_valid = take | busy
        cur = self._pass_leaves(src, pass_idx, ident)
        first = k_issue == 0
        lastp = Mux(take, P == 1, ph == P - 1)
        tag = Cat(src.pixel, first, lastp)
        acc_ready = Signal()
        root, tag_o, valid_o, ready_in = self._tree(m, cur, tag, issue_valid, acc_ready, S)
        pw = len(src.pixel)
        pix_o, first_o, last_o = tag_o[:pw], tag_o[pw], tag_o[pw + 1]
        # The pass accumulator: (K, A) <- (K + A K_k, A A_k); a ray's result leaves through
        # stages - 1 delay registers.
        acc = Signal(ll)
        accv = ll(Mux(first_o, ident, acc.as_value()))
        k0, k1, k2, a = self._node(accv, root)
        # Output pipeline (elastic): the finished ray, then stages - 1 delays.
        v_prev = valid_o & last_o
        d_prev = Cat(pix_o, k0, k1, k2)
        regs = []
        for st in range(S):
            v = Signal(name=f"acc_v{st}")
            d = Signal(len(d_prev), name=f"acc_d{st}")
            regs.append((v, d, v_prev, d_prev))
            v_prev, d_prev = v, d
        readies = _readies([r[0] for r in regs], out.ready)
        for (v, d, vs, ds), r in zip(regs, readies):
            with m.If(r):
                m.d.sync += [v.eq(vs), d.eq(ds)]
        # The tree's root moves on when the accumulator can take it: always, unless it is a
        # ray's last pass and the output stage is full.
        root_ready = ~last_o | readies[0]
        m.d.comb += [tree_ready.eq(ready_in), acc_ready.eq(root_ready)]
        with m.If(valid_o & root_ready):
            m.d.sync += [acc.k0.eq(k0), acc.k1.eq(k1), acc.k2.eq(k2), acc.a.eq(a)]
        b = p.bits
        v_last, d_last = regs[-1][0], regs[-1][1]
        m.d.comb += [out.valid.eq(v_last), out.payload.pixel.eq(d_last[:pw]),
                     out.payload.k0.eq(d_last[pw:pw + b]), out.payload.k1.eq(d_last[pw + b:pw + 2 * b]),
                     out.payload.k2.eq(d_last[pw + 2 * b:pw + 3 * b])]
        return m


def _readies(valids: list, ready_out) -> list:
    """The ready of each stage of an elastic pipeline whose stages hold ``valids`` (first
    to last) before a consumer's ``ready_out``: a stage loads when it is empty or its
    item moves on (``~valid | ready of the next``)."""
    ready_next = ready_out
    readies = []
    for v in reversed(valids):
        ready_next = ~v | ready_next
        readies.append(ready_next)
    return readies[::-1]
