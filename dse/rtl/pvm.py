"""The PVM: ``vmu.nodes`` VMU nodes, each with its X, Y and Z plane banks (memories).

Node k holds the planes i = k, k + nodes, k + 2 nodes, ... of each axis (ceil(n / nodes)
= P of them: folded nodes when P > 1).  Per ray every node computes its own address,
position = entry + i step on its plane i, voxel = floor(position + 1/2) on each in-plane
axis (``rdpfixed``: entry and step are multiples of 2^-F), and all nodes read in the
same clock; a folded node reads its planes in turn, one a clock.  A sample outside the
volume reads 0; a plane behind the eye is flagged (the LUT makes it an identity leaf).

The banks start with the scene's volume (the simulation's initial contents) and have a
write port for the SCU (``load_*``, one bank at a time), so synthesis keeps them as RAMs
whatever the volume.

Timing: the ray is taken in the clock the first plane's address goes to the banks
(synchronous read), so a ray takes P clocks (the model's ceil(n / nodes) memory cycles
of one clock) and the PVM holds one ray (blocking after service: the next ray is taken in
the clock the samples leave).
"""

from __future__ import annotations

from amaranth import Array, C, Cat, Module, Mux, Signal, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import In, Out

from .layouts import ray_layout, samples_layout

__all__ = ["Pvm"]


class Pvm(wiring.Component):
    def __init__(self, p) -> None:
        self.p = p
        depth = max(len(b) for node in p.banks for b in node)
        super().__init__({"i": In(stream.Signature(ray_layout(p))),
                          "o": Out(stream.Signature(samples_layout(p))),
                          # The SCU's write port: bank load_sel = 3 node + axis.
                          "load_en": In(1), "load_sel": In(range(3 * p.nodes)),
                          "load_addr": In(range(max(depth, 2))), "load_data": In(8)})

    def elaborate(self, platform):
        p = self.p
        m = Module()
        F, P, K, n = p.frac_bits, p.passes, p.nodes, p.n
        inp, out = self.i, self.o
        busy = Signal()
        ph = Signal(range(max(P, 2)))          # the pass whose data is on the banks' outputs
        last = ph == P - 1
        in_ready = ~busy | (last & out.ready)
        accept = inp.valid & in_ready
        m.d.comb += [inp.ready.eq(in_ready), out.valid.eq(busy & last)]
        ray = Signal(ray_layout(p))
        with m.If(accept):
            m.d.sync += [ray.eq(inp.payload), busy.eq(1), ph.eq(0)]
        with m.Elif(busy & ~last):
            m.d.sync += ph.eq(ph + 1)
        with m.Elif(busy & last & out.ready):
            m.d.sync += busy.eq(0)
        # Address generation from the incoming ray (first pass) or the held one.
        src = Mux(accept, inp.payload.as_value(), ray.as_value())
        src = ray_layout(p)(src)
        pass_no = Mux(accept, 0, ph + 1)
        issue = accept | (busy & ~last)
        half = 1 << (F - 1)
        dims = p.dims
        shapes = [p.bank_shape(a) for a in range(3)]
        nb_s = Array(C(shapes[a][0], 8) for a in range(3))[src.axis]
        nc_s = Array(C(shapes[a][1], 8) for a in range(3))[src.axis]
        na_s = Array(C(dims[a], 8) for a in range(3))[src.axis]
        plane_words = Array(C(shapes[a][0] * shapes[a][1], 16) for a in range(3))[src.axis]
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
            ib = (pos_b + half) >> F
            ic = (pos_c + half) >> F
            inb = ((ib >= 0) & (ib < nb_s) & (ic >= 0) & (ic < nc_s) & (i < na_s))
            front = Mux(src.sign, i_f > src.oa, i_f < src.oa)
            depth = max(len(p.banks[k][a]) for a in range(3))
            addr = Signal(range(max(depth, 2)), name=f"addr{k}")
            m.d.comb += addr.eq(Mux(inb, pass_no * plane_words + ib.as_unsigned() * nc_s
                                    + ic.as_unsigned(), 0))
            inb_r = Signal(name=f"inb{k}")
            front_r = Signal(name=f"front{k}")
            with m.If(issue):
                m.d.sync += [inb_r.eq(inb), front_r.eq(front)]
            datas = []
            for a in range(3):
                mem = memory.Memory(shape=unsigned(8), depth=len(p.banks[k][a]),
                                    init=p.banks[k][a])
                m.submodules[f"bank{k}_{'xyz'[a]}"] = mem
                rp = mem.read_port()
                wp = mem.write_port()
                m.d.comb += [rp.addr.eq(addr), rp.en.eq(issue), wp.addr.eq(self.load_addr),
                             wp.data.eq(self.load_data),
                             wp.en.eq(self.load_en & (self.load_sel == 3 * k + a))]
                datas.append(rp.data)
            v = Mux(inb_r, Array(datas)[axis_r], 0)
            v_now.append(v)
            f_now.append(front_r)
        # Collected passes 0 ... P-2; the last pass comes straight from the banks.
        coll_v = [[Signal(8, name=f"cv{k}_{j}") for j in range(P - 1)] for k in range(K)]
        coll_f = [[Signal(name=f"cf{k}_{j}") for j in range(P - 1)] for k in range(K)]
        for j in range(P - 1):
            with m.If(busy & (ph == j)):
                for k in range(K):
                    m.d.sync += [coll_v[k][j].eq(v_now[k]), coll_f[k][j].eq(f_now[k])]
        fronts = []
        for i in range(n):
            k, j = i % K, i // K
            vi, fi = (v_now[k], f_now[k]) if j == P - 1 else (coll_v[k][j], coll_f[k][j])
            m.d.comb += out.payload.v[i].eq(vi)
            fronts.append(fi)
        m.d.comb += [out.payload.front.eq(Cat(*fronts)), out.payload.pixel.eq(ray.pixel),
                     out.payload.sign.eq(ray.sign), out.payload.level.eq(ray.level)]
        return m
