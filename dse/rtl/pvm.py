"""The PVM: ``vmu.nodes`` VMU nodes, each with its X, Y and Z plane banks (memories).

Node k holds the planes i = k, k + nodes, k + 2 nodes, ... of each axis (ceil(n / nodes)
= P of them: folded nodes when P > 1).  Per ray every node computes its own address,
position = entry + i step on its plane i, voxel = floor(position + 1/2) on each in-plane
axis (``rdpfixed``: entry and step are multiples of 2^-F), and all nodes read in the
same clock; a folded node reads its planes in turn, one a clock.  A sample outside the
volume reads 0; a plane behind the eye is flagged (the LUT makes it an identity leaf).

The banks start empty in the design (a simulation may start them with its first view's
volume, the state the SCU's load leaves) and have a write port for the SCU (``load_*``,
one bank at a time); each holds ceil(n / nodes) planes of n x n voxels whatever the
scene's volume, whose edges come in ``dims`` at each frame's start.

Continuous model (``vmu.interpolation: continuous``, single-ported banks): a node reads the
4 voxels around its sample, (fb, fc), (fb + 1, fc), (fb, fc + 1), (fb + 1, fc + 1) with
fb = floor(position), one a clock from its one bank, and its RALU computes the bilinear
value exactly in integers: with X, W the positions' F fraction bits,
P = v0 2^F + X (v1 - v0), Q = v2 2^F + X (v3 - v2), V = P 2^F + W (Q - P) (= the value
times 2^2F) and the LUT address (V + 2^(2F-1)) >> 2F, the nearest integer, halves up: what
the emulator's float64 lerps give, which are exact on these multiples of 2^-F.  Each of the
4 voxels outside the volume reads 0.

Timing: the ray is taken in the clock the first plane's address goes to the banks
(synchronous read); each read is a memory cycle of C = memory.cycle_ns clocks (the bank
controller's wait states: the address is issued in the cycle's first clock and the data
held until the next read), so a ray takes P · R · C clocks (the model's ceil(n / nodes) ·
reads memory cycles; R = 4 reads a plane for the continuous model, 1 for the discrete) and
the PVM holds one ray (blocking after service: the next ray is taken in the clock the
samples leave).
"""

from __future__ import annotations

from amaranth import Array, C, Cat, Module, Mux, Signal, unsigned
from amaranth.lib import data, memory, stream, wiring
from amaranth.lib.wiring import In, Out

from .counters import activity
from ..geometry.raysetup import IN_PLANE_AXES
from .hold import hold_ray
from .layouts import ray_layout, samples_layout

__all__ = ["Pvm", "bank_depth"]


def bank_depth(p) -> int:
    """Words of each bank of the twin ``p``: its planes (ceil(n / nodes)) of n x n voxels,
    or of ceil(n/2) x ceil(n/2) with split banks (whatever the scene's volume: the SCU
    loads it through ``load_*``, and the volume's edges come in ``dims``)."""
    side = (p.n + 1) // 2 if p.split_banks else p.n
    return p.passes * side * side


class Pvm(wiring.Component):
    """The PVM of the twin ``p`` (``params.RtlParams``): stream ports ``i`` (the RDP's
    rays) and ``o`` (the samples), and the SCU's bank write port ``load_*``."""

    def __init__(self, p) -> None:
        self.p = p
        depth = bank_depth(p)
        super().__init__({"i": In(stream.Signature(ray_layout(p))),
                          "o": Out(stream.Signature(samples_layout(p))),
                          # The SCU's write port: bank load_sel = 3 node + axis.
                          "load_en": In(1),
                          "load_sel": In(range((12 if p.split_banks else 3) * p.nodes)),
                          "load_addr": In(range(max(depth, 2))), "load_data": In(8),
                          # The volume's edges (nx, ny, nz), from the RDP (loaded per frame).
                          "dims": In(data.ArrayLayout(unsigned(8), 3))})
        self.act = activity("pvm")

    def elaborate(self, platform):
        """The hold (one ray, P passes of R reads), each node's address, banks and value
        (:meth:`_node`, or :meth:`_split_node` with split banks), and the samples out
        (:meth:`_collect`)."""
        p = self.p
        m = Module()
        F, P, K, R = p.frac_bits, p.passes, p.nodes, p.reads
        hold = hold_ray(m, self.i, self.o, P * R, ray_layout(p), "ray",
                        wait=p.clocks.memory_cycle)
        act = self.act
        m.d.comb += [act.busy.eq(hold.busy & ~hold.blocked), act.starved.eq(~hold.busy),
                     act.blocked.eq(hold.blocked), act.take.eq(hold.take),
                     act.leave.eq(self.o.valid & self.o.ready)]
        # Address generation from the incoming ray (first pass) or the held one.
        src, issue = hold.src, hold.issue
        if R == 1:
            pass_no, rd = hold.step, None
        else:
            step = hold.step
            pass_no = step >> 2               # R = 4
            rd = step[0], step[1]             # read r: voxel (fb + r % 2, fc + r // 2)
        dims = self.dims
        sizes = (Array(dims[IN_PLANE_AXES[a][0]] for a in range(3))[src.axis],
                 Array(dims[IN_PLANE_AXES[a][1]] for a in range(3))[src.axis],
                 Array(dims[a] for a in range(3))[src.axis])
        plane_words = C(p.n * p.n, 16)
        axis_r = Signal(2)
        with m.If(issue):
            m.d.sync += axis_r.eq(src.axis)
        v_now = []
        f_now = []
        for k in range(K):
            i = pass_no * K + k if P > 1 else C(k, 8)
            i_f = (i << F).as_signed()
            pos_b = src.eb + i * src.sb
            pos_c = src.ec + i * src.sc
            front = Mux(src.sign, i_f > src.oa, i_f < src.oa)
            if p.split_banks:
                v, front_r = self._split_node(m, k, i, pos_b, pos_c, front, issue, pass_no,
                                              src.axis, axis_r, sizes[2])
            else:
                v, front_r = self._node(m, k, i, pos_b, pos_c, front, hold, pass_no, rd,
                                        sizes, plane_words, axis_r)
            v_now.append(v)
            f_now.append(front_r)
        self._collect(m, hold, v_now, f_now)
        return m

    def _node(self, m, k, i, pos_b, pos_c, front, hold, pass_no, rd, sizes, plane_words,
              axis_r):
        """Node k with one bank per axis: the address of its sample (or, continuous, of
        the read ``rd`` = (r % 2, r // 2) of its four), the banks, and the value.  Returns
        the node's value on the banks' outputs and its in-front flag (both of the step
        issued in the clock before)."""
        p, F, R = self.p, self.p.frac_bits, self.p.reads
        nb_s, nc_s, na_s = sizes
        issue = hold.issue
        if R == 1:
            half = 1 << (F - 1)
            ib = (pos_b + half) >> F
            ic = (pos_c + half) >> F
        else:
            ib = (pos_b >> F) + rd[0]
            ic = (pos_c >> F) + rd[1]
            frac_b = Signal(F, name=f"xb{k}")
            frac_c = Signal(F, name=f"xc{k}")
            with m.If(issue):
                m.d.sync += [frac_b.eq(pos_b[:F]), frac_c.eq(pos_c[:F])]
        inb = ((ib >= 0) & (ib < nb_s) & (ic >= 0) & (ic < nc_s) & (i < na_s))
        depth = bank_depth(p)
        addr = Signal(range(max(depth, 2)), name=f"addr{k}")
        m.d.comb += addr.eq(Mux(inb, pass_no * plane_words + ib.as_unsigned() * p.n
                                + ic.as_unsigned(), 0))
        inb_r = Signal(name=f"inb{k}")
        front_r = Signal(name=f"front{k}")
        with m.If(issue):
            m.d.sync += [inb_r.eq(inb), front_r.eq(front)]
        datas = []
        for a in range(3):
            mem = memory.Memory(shape=unsigned(8), depth=depth, init=self._init(3 * k + a))
            m.submodules[f"bank{k}_{'xyz'[a]}"] = mem
            datas.append(self._bank_ports(m, mem, addr, issue, 3 * k + a))
        v = Mux(inb_r, Array(datas)[axis_r], 0)
        if R > 1:
            v = self._bilinear(m, k, v, hold.busy, hold.ph, frac_b, frac_c, F)
        return v, front_r

    def _init(self, sel: int) -> list:
        """Bank ``sel``'s initial words: none (zeros) in the design; in a simulation
        whose ``p`` carries a view, the words the SCU's load of that view leaves there."""
        if self.p.banks is None:
            return []
        if not hasattr(self, "_loads"):
            from .params import view_loads
            self._loads = dict(view_loads(self.p)["banks"])
        return self._loads[sel]

    def _bank_ports(self, m, mem, addr, issue, sel: int):
        """Bank ``mem``'s read port at ``addr`` (enabled by ``issue``) and its write port
        for the SCU (bank number ``sel``); returns the read data."""
        rp = mem.read_port()
        wp = mem.write_port()
        m.d.comb += [rp.addr.eq(addr), rp.en.eq(issue), wp.addr.eq(self.load_addr),
                     wp.data.eq(self.load_data),
                     wp.en.eq(self.load_en & (self.load_sel == sel))]
        return rp.data

    def _collect(self, m, hold, v_now, f_now) -> None:
        """The samples out: passes 0 ... P-2 collected in registers as they are read, the
        last pass straight from the banks, with the held ray's pixel, sign and level."""
        p, out = self.p, self.o
        P, K, R = p.passes, p.nodes, p.reads
        busy, ph, ray = hold.busy, hold.ph, hold.held
        coll_v = [[Signal(8, name=f"cv{k}_{j}") for j in range(P - 1)] for k in range(K)]
        coll_f = [[Signal(name=f"cf{k}_{j}") for j in range(P - 1)] for k in range(K)]
        for j in range(P - 1):
            with m.If(busy & (ph == j * R + R - 1)):
                for k in range(K):
                    m.d.sync += [coll_v[k][j].eq(v_now[k]), coll_f[k][j].eq(f_now[k])]
        fronts = []
        for i in range(p.n):
            k, j = i % K, i // K
            vi, fi = (v_now[k], f_now[k]) if j == P - 1 else (coll_v[k][j], coll_f[k][j])
            m.d.comb += out.payload.v[i].eq(vi)
            fronts.append(fi)
        m.d.comb += [out.payload.front.eq(Cat(*fronts)), out.payload.pixel.eq(ray.pixel),
                     out.payload.sign.eq(ray.sign), out.payload.level.eq(ray.level)]

    def _split_node(self, m, k, i, pos_b, pos_c, front, issue, pass_no, axis, axis_r, na_s):
        """Node k with split banks: each axis's bank in four by the parity of (b, c), so the
        4 voxels around a sample are in four banks and are read in one clock.  Returns the
        node's value on the banks' outputs and its in-front flag (both of the step issued
        in the clock before)."""
        p, F = self.p, self.p.frac_bits
        fb, fc = pos_b >> F, pos_c >> F
        xb, xc = Signal(F, name=f"xb{k}"), Signal(F, name=f"xc{k}")
        pb, pc = Signal(name=f"pb{k}"), Signal(name=f"pc{k}")      # parities of fb, fc
        front_r = Signal(name=f"front{k}")
        with m.If(issue):
            m.d.sync += [xb.eq(pos_b[:F]), xc.eq(pos_c[:F]), pb.eq(fb[0]), pc.eq(fc[0]),
                         front_r.eq(front)]
        dims = self.dims
        half = (p.n + 1) // 2
        nb_s = Array(dims[IN_PLANE_AXES[a][0]] for a in range(3))[axis]
        nc_s = Array(dims[IN_PLANE_AXES[a][1]] for a in range(3))[axis]
        hc_s = C(half, 8)
        plane_q = C(half * half, 16)
        got = {}                    # (qb, qc) -> the in-bounds-masked word of that bank
        for qb in (0, 1):
            for qc in (0, 1):
                # The neighbour (fb + db, fc + dc) whose parity is (qb, qc).
                b = fb + (qb ^ fb[0])
                c = fc + (qc ^ fc[0])
                inb = (b >= 0) & (b < nb_s) & (c >= 0) & (c < nc_s) & (i < na_s)
                depth = bank_depth(p)
                addr = Signal(range(max(depth, 2)), name=f"addr{k}_{qb}{qc}")
                m.d.comb += addr.eq(Mux(inb, pass_no * plane_q
                                        + (b.as_unsigned() >> 1) * hc_s
                                        + (c.as_unsigned() >> 1), 0))
                inb_r = Signal(name=f"inb{k}_{qb}{qc}")
                with m.If(issue):
                    m.d.sync += inb_r.eq(inb)
                datas = []
                for a in range(3):
                    mem = memory.Memory(shape=unsigned(8), depth=depth,
                                        init=self._init(12 * k + 4 * a + 2 * qb + qc))
                    m.submodules[f"bank{k}_{'xyz'[a]}{qb}{qc}"] = mem
                    # Ports made unnamed (a tuple assignment), unlike _bank_ports' "rp"
                    # and "wp": the names of the Verilog's wires, and so the committed
                    # designs' verilog_sha256, follow from it.
                    rp, wp = mem.read_port(), mem.write_port()
                    sel = 12 * k + 4 * a + 2 * qb + qc
                    m.d.comb += [rp.addr.eq(addr), rp.en.eq(issue),
                                 wp.addr.eq(self.load_addr), wp.data.eq(self.load_data),
                                 wp.en.eq(self.load_en & (self.load_sel == sel))]
                    datas.append(rp.data)
                got[qb, qc] = Mux(inb_r, Array(datas)[axis_r], 0)
        # Neighbour (db, dc) is in bank (db ^ pb, dc ^ pc).
        v = []
        for db, dc in ((0, 0), (1, 0), (0, 1), (1, 1)):
            sel = Cat(C(dc, 1) ^ pc, C(db, 1) ^ pb)           # index 2 qb + qc
            v.append(Array(got[q] for q in ((0, 0), (0, 1), (1, 0), (1, 1)))[sel])
        return self._ralu(m, k, *v, xb, xc, F), front_r

    @staticmethod
    def _bilinear(m, k, v, busy, ph, xb, xc, F):
        """Node k's RALU on single-ported banks: the first three reads of a plane into
        registers, the bilinear value combinational with the fourth (its weights: the
        registered fraction bits)."""
        regs = [Signal(8, name=f"vr{k}_{r}") for r in range(3)]
        for r in range(3):
            with m.If(busy & (ph[:2] == r)):
                m.d.sync += regs[r].eq(v)
        return Pvm._ralu(m, k, *regs, v, xb, xc, F)

    @staticmethod
    def _ralu(m, k, *args):
        """The bilinear value of v0 ... v3 (voxels (fb, fc), (fb + 1, fc), (fb, fc + 1),
        (fb + 1, fc + 1)) with weights xb, xc (F fraction bits), nearest integer."""
        *vs, xb, xc, F = args

        def sx(x):                     # an unsigned word as a signed one, one bit wider
            return Cat(x, C(0, 1)).as_signed()

        v0, v1, v2, v3 = (sx(x) for x in vs)
        wb, wc = sx(xb), sx(xc)
        lo = (v0 << F) + wb * (v1 - v0)          # the value times 2^F on row fc
        hi = (v2 << F) + wb * (v3 - v2)          # ... on row fc + 1
        val = (lo << F) + wc * (hi - lo)         # times 2^2F, 0 <= val <= 255 2^2F
        out = Signal(8, name=f"ralu{k}")
        m.d.comb += out.eq((val + (1 << (2 * F - 1))) >> (2 * F))
        return out
