"""The RDP: scans the screen, sets up each pixel's ray in fixed point, sends those that
meet the volume (the arithmetic of ``dse.geometry.rdpfixed``, bit for bit).

One pixel at a time, as the event model's RDP (one set-up register):

    SETUP   1 clock   principal axis and sign of d; the divider is loaded
    DIVIDE  ceil((F+1)/4)  restoring division, four quotient bits a clock (s_b, s_c in
                      parallel; the last clock's extra bits are dropped: floor of a floor)
    ENTRY   1         s = +-quotient; entry e = o_b - round(o_a s / 2^F)
    TEST1   1         segment end points, e_b hc, e_c hb and the two cross products
    TEST2   1         bounding boxes, corner signs, Delta-d table: dispatch or next pixel
    SEND    1 (+ wait) the ray is offered to the FIFO; the next pixel starts once it is taken

so a pixel costs ``pixel_test_cycles`` = ceil((F+1)/4) + 4 clocks and a dispatched ray
``ray_setup_cycles`` = 1 more (plus any wait for room).  ``pixel_start`` is high in a
pixel's first clock, ``scan_end`` once the last pixel is done.

Culling by spans (``rdp.cull_mode: spans``, with culling on): each row starts with its span
set-up,

    SPAN    1 clock   the row's entry of the span table is read (synchronous memory)
    SPAN2   1         (x_first, x_last): o, d and the pixel number of x_first (constant
                      multiplies); an empty row goes on to the next row's SPAN

so ``SPAN_SETUP_CYCLES`` = 2 a row, and then only the pixels x_first ... x_last are visited,
each through the same clocks as above (the test is kept: it computes the Delta-d table,
and a pixel inside the span that failed it would not be sent).  The span table is the
SCU's, computed per frame as it rounds the camera: for each row the first and last pixel
whose ray passes the box test (the exact rule of docs/machine-model.md, "The RDP's
culling"); ``span_start`` is high in a row's SPAN clock.
"""

from __future__ import annotations

from amaranth import Array, C, Cat, Module, Mux, Signal, signed, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import Out

from .layouts import ray_layout

__all__ = ["Rdp", "pixel_test_cycles", "RAY_SETUP_CYCLES", "SPAN_SETUP_CYCLES"]

RAY_SETUP_CYCLES = 1
#: Clocks of a row's span set-up (table read, then the row's first pixel).
SPAN_SETUP_CYCLES = 2
#: Quotient bits the divider produces per clock (a chain of that many subtract-compares).
DIV_BITS_PER_CLOCK = 4


def divide_clocks(p) -> int:
    return -(-(p.frac_bits + 1) // DIV_BITS_PER_CLOCK)


def pixel_test_cycles(p) -> int:
    """Clocks of one pixel's test: set-up, the division, entry, two test clocks."""
    return divide_clocks(p) + 4


IN_PLANE = ((1, 2), (0, 2), (0, 1))


class Rdp(wiring.Component):
    def __init__(self, p) -> None:
        self.p = p
        ports = {"o": Out(stream.Signature(ray_layout(p))),
                 "pixel_start": Out(1), "scan_end": Out(1)}
        if p.spans:
            ports["span_start"] = Out(1)
        super().__init__(ports)

    def elaborate(self, platform):
        p = self.p
        m = Module()
        W, F = p.word_bits, p.frac_bits
        cam = p.cam
        w, h = p.width, p.height
        sw = signed(W)
        o = [Signal(sw, init=cam.o0[i], name=f"o{i}") for i in range(3)]
        d = [Signal(sw, init=cam.d0[i], name=f"d{i}") for i in range(3)]
        orow = [Signal(sw, init=cam.o0[i], name=f"orow{i}") for i in range(3)]
        drow = [Signal(sw, init=cam.d0[i], name=f"drow{i}") for i in range(3)]
        col = Signal(range(max(w, 2)))
        row = Signal(range(max(h, 2)))
        pix = Signal(self.o.payload.pixel.shape())

        # --- SETUP: axis, sign, divider operands (combinational from o, d)
        ad = [abs(x) for x in d]
        a1 = ad[1] > ad[0]
        amax01 = Mux(a1, ad[1], ad[0])
        axis_c = Mux(ad[2] > amax01, 2, Mux(a1, 1, 0))
        ax = Signal(2)
        sgn = Signal()
        divisor = Signal(W)
        rb = Signal(W + 2)
        rc = Signal(W + 2)
        n_div = divide_clocks(p)
        q_bits = n_div * DIV_BITS_PER_CLOCK
        extra = q_bits - (F + 1)
        qb = Signal(q_bits)
        qc = Signal(q_bits)
        negb = Signal()
        negc = Signal()
        oa = Signal(sw)
        ob = Signal(sw)
        oc = Signal(sw)
        step_no = Signal(range(n_div + 1))
        sb = Signal(signed(F + 2))
        sc = Signal(signed(F + 2))
        eb = Signal(sw)
        ec = Signal(sw)
        level = Signal(self.o.payload.level.shape())

        def pick(vals, a, idx):
            return Array(vals[IN_PLANE[k][idx]] if idx is not None else vals[k]
                         for k in range(3))[a]

        da_c = pick(d, axis_c, None)
        db_c = pick(d, axis_c, 0)
        dc_c = pick(d, axis_c, 1)

        # --- ENTRY (combinational from the divider)
        qbs = Cat(qb[extra:], C(0, 1)).as_signed()
        qcs = Cat(qc[extra:], C(0, 1)).as_signed()
        sb_c = Mux(negb, -qbs, qbs)
        sc_c = Mux(negc, -qcs, qcs)
        half = C(1 << (F - 1), F + 1)
        eb_c = ob - ((oa * sb_c + half) >> F)
        ec_c = oc - ((oa * sc_c + half) >> F)

        # --- TEST1 (combinational from ENTRY's registers)
        dims = p.dims
        na = Array(C(dims[k] - 1, 8) for k in range(3))[ax]
        nb = Array(C(dims[IN_PLANE[k][0]] - 1, 8) for k in range(3))[ax]
        nc = Array(C(dims[IN_PLANE[k][1]] - 1, 8) for k in range(3))[ax]
        one = 1 << F
        ha = na * one
        far_b = eb + na * sb
        far_c = ec + na * sc
        eye_lo = sgn & (oa > 0)
        eye_hi = ~sgn & (oa < ha)
        nonempty_c = Mux(sgn, oa < ha, oa > 0)
        ew = W + 2
        p0b, p0c, p1b, p1c = (Signal(signed(ew), name=nm) for nm in ("p0b", "p0c", "p1b", "p1c"))
        pw = 2 * ew + 2
        c0 = Signal(signed(pw))
        ebhc = Signal(signed(pw))
        echb = Signal(signed(pw))
        nonempty = Signal()
        sq = Signal(unsigned(2 * F + 4))
        p0b_c = Mux(eye_lo, ob, eb)
        p0c_c = Mux(eye_lo, oc, ec)
        p1b_c = Mux(eye_hi, ob, far_b)
        p1c_c = Mux(eye_hi, oc, far_c)
        e_b_c = p1b_c - p0b_c
        e_c_c = p1c_c - p0c_c

        # --- TEST2 (combinational from TEST1's registers)
        hb = nb * one
        hc = nc * one
        bbox = ((Mux(p0b < p1b, p0b, p1b) <= hb) & (Mux(p0b > p1b, p0b, p1b) >= 0)
                & (Mux(p0c < p1c, p0c, p1c) <= hc) & (Mux(p0c > p1c, p0c, p1c) >= 0))
        crs = [-c0, ebhc - c0, -echb - c0, ebhc - echb - c0]   # corners (0,0) (hb,0) (0,hc) (hb,hc)
        all_pos = crs[0] > 0
        all_neg = crs[0] < 0
        for cr in crs[1:]:
            all_pos = all_pos & (cr > 0)
            all_neg = all_neg & (cr < 0)
        hit = nonempty & bbox & ~all_pos & ~all_neg if p.culling else C(1, 1)
        dd2 = sq + (1 << (2 * F))
        lvl = C(0, self.o.payload.level.shape().width)
        for t in p.thresholds:
            lvl = lvl + (dd2 >= t)

        m.d.comb += [
            self.o.payload.pixel.eq(pix), self.o.payload.axis.eq(ax),
            self.o.payload.sign.eq(sgn), self.o.payload.oa.eq(oa),
            self.o.payload.eb.eq(eb), self.o.payload.ec.eq(ec),
            self.o.payload.sb.eq(sb), self.o.payload.sc.eq(sc),
            self.o.payload.level.eq(level),
        ]

        def next_pixel():
            last_col = col == w - 1
            with m.If(last_col):
                m.d.sync += col.eq(0)
                with m.If(row == h - 1):
                    m.next = "DONE"
                with m.Else():
                    m.d.sync += row.eq(row + 1)
                    m.next = "SETUP"
                for k in range(3):
                    m.d.sync += [orow[k].eq(orow[k] + cam.oq[k]), o[k].eq(orow[k] + cam.oq[k]),
                                 drow[k].eq(drow[k] + cam.dq[k]), d[k].eq(drow[k] + cam.dq[k])]
            with m.Else():
                m.d.sync += col.eq(col + 1)
                m.next = "SETUP"
                for k in range(3):
                    m.d.sync += [o[k].eq(o[k] + cam.oc[k]), d[k].eq(d[k] + cam.dc[k])]
            m.d.sync += pix.eq(pix + 1)

        if p.spans:
            # The span table: per row valid, x_first, x_last (the SCU's, per frame).
            cb = max(1, (w - 1).bit_length())
            init = [0 if e is None else (1 << 2 * cb) | (e[0] << cb) | e[1]
                    for e in p.span_table]
            tab = memory.Memory(shape=unsigned(2 * cb + 1), depth=h, init=init)
            m.submodules.spans = tab
            trp = tab.read_port()
            m.d.comb += trp.addr.eq(row)
            span_last = Signal(range(max(w, 2)))
            first = trp.data[cb:2 * cb]

            def next_row():
                with m.If(row == h - 1):
                    m.next = "DONE"
                with m.Else():
                    m.d.sync += row.eq(row + 1)
                    m.next = "SPAN"
                    for k in range(3):
                        m.d.sync += [orow[k].eq(orow[k] + cam.oq[k]),
                                     drow[k].eq(drow[k] + cam.dq[k])]

            def next_pixel():                       # noqa: F811  (the spans RDP's)
                with m.If(col == span_last):
                    next_row()
                with m.Else():
                    m.d.sync += [col.eq(col + 1), pix.eq(pix + 1)]
                    m.next = "SETUP"
                    for k in range(3):
                        m.d.sync += [o[k].eq(o[k] + cam.oc[k]), d[k].eq(d[k] + cam.dc[k])]

        with m.FSM(init="SPAN" if p.spans else "SETUP"):
            if p.spans:
                with m.State("SPAN"):
                    m.d.comb += self.span_start.eq(1)
                    m.next = "SPAN2"
                with m.State("SPAN2"):
                    with m.If(trp.data[2 * cb]):
                        m.d.sync += [col.eq(first), span_last.eq(trp.data[:cb]),
                                     pix.eq(row * w + first)]
                        for k in range(3):
                            m.d.sync += [o[k].eq(orow[k] + first * cam.oc[k]),
                                         d[k].eq(drow[k] + first * cam.dc[k])]
                        m.next = "SETUP"
                    with m.Else():
                        next_row()
            with m.State("SETUP"):
                m.d.comb += self.pixel_start.eq(1)
                m.d.sync += [
                    ax.eq(axis_c), sgn.eq(da_c > 0), divisor.eq(abs(da_c)),
                    rb.eq(abs(db_c)), rc.eq(abs(dc_c)), qb.eq(0), qc.eq(0),
                    negb.eq((db_c >= 0) != (da_c > 0)), negc.eq((dc_c >= 0) != (da_c > 0)),
                    oa.eq(pick(o, axis_c, None)), ob.eq(pick(o, axis_c, 0)),
                    oc.eq(pick(o, axis_c, 1)), step_no.eq(0),
                ]
                m.next = "DIVIDE"
            with m.State("DIVIDE"):
                for r, q in ((rb, qb), (rc, qc)):
                    rv, qv = r, q
                    for _ in range(DIV_BITS_PER_CLOCK):
                        ge = rv >= divisor
                        rv = (Mux(ge, rv - divisor, rv) << 1)[:W + 2]
                        qv = Cat(ge, qv[:-1])
                    m.d.sync += [r.eq(rv), q.eq(qv)]
                m.d.sync += step_no.eq(step_no + 1)
                with m.If(step_no == n_div - 1):
                    m.next = "ENTRY"
            with m.State("ENTRY"):
                m.d.sync += [sb.eq(sb_c), sc.eq(sc_c), eb.eq(eb_c), ec.eq(ec_c)]
                m.next = "TEST1"
            with m.State("TEST1"):
                m.d.sync += [p0b.eq(p0b_c), p0c.eq(p0c_c), p1b.eq(p1b_c), p1c.eq(p1c_c),
                             c0.eq(e_b_c * p0c_c - e_c_c * p0b_c),
                             ebhc.eq(e_b_c * (nc * one)), echb.eq(e_c_c * (nb * one)),
                             nonempty.eq(nonempty_c), sq.eq(sb * sb + sc * sc)]
                m.next = "TEST2"
            with m.State("TEST2"):
                m.d.sync += level.eq(lvl)
                with m.If(hit):
                    m.next = "SEND"
                with m.Else():
                    next_pixel()
            with m.State("SEND"):
                m.d.comb += self.o.valid.eq(1)
                with m.If(self.o.ready):
                    next_pixel()
            with m.State("DONE"):
                m.d.comb += self.scan_end.eq(1)
        return m
