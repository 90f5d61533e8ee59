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

from types import SimpleNamespace

from amaranth import Array, C, Cat, Module, Mux, Signal, signed, unsigned
from amaranth.lib import memory, stream, wiring
from amaranth.lib.wiring import Out

from ..geometry.raysetup import IN_PLANE_AXES
from .layouts import ray_layout

__all__ = ["Rdp", "pixel_test_cycles", "RAY_SETUP_CYCLES", "SPAN_SETUP_CYCLES"]

RAY_SETUP_CYCLES = 1
#: Clocks of a row's span set-up (table read, then the row's first pixel).
SPAN_SETUP_CYCLES = 2
#: Quotient bits the divider produces per clock (a chain of that many subtract-compares).
DIV_BITS_PER_CLOCK = 4


def divide_clocks(p) -> int:
    """Clocks of the divider: ceil((F + 1) / 4) for the F + 1 quotient bits of a step."""
    return -(-(p.frac_bits + 1) // DIV_BITS_PER_CLOCK)


def pixel_test_cycles(p) -> int:
    """Clocks of one pixel's test: set-up, the division, entry, two test clocks."""
    return divide_clocks(p) + 4


class Rdp(wiring.Component):
    """The RDP of the twin ``p`` (``params.RtlParams``): stream port ``o`` (the rays), and
    the flags ``pixel_start``, ``scan_end`` (and ``span_start`` when it culls by spans)."""

    def __init__(self, p) -> None:
        self.p = p
        ports = {"o": Out(stream.Signature(ray_layout(p))),
                 "pixel_start": Out(1), "scan_end": Out(1)}
        if p.spans:
            ports["span_start"] = Out(1)
        super().__init__(ports)

    def elaborate(self, platform):
        """The scan's registers, the datapath of each clock of a pixel (and of a row's
        span set-up), and the FSM that steps through them."""
        # The datapath is built in the order of the clocks above, one method a stage; the
        # registers keep the names of the variables they are assigned to (Amaranth names
        # signals after them), which the committed designs' verilog_sha256 depends on.
        m = Module()
        r = SimpleNamespace()
        self._scan_registers(r)
        self._setup_stage(r)
        self._entry_stage(r)
        self._test_stages(r)
        pay = self.o.payload
        m.d.comb += [
            pay.pixel.eq(r.pix), pay.axis.eq(r.ax), pay.sign.eq(r.sgn), pay.oa.eq(r.oa),
            pay.eb.eq(r.eb), pay.ec.eq(r.ec), pay.sb.eq(r.sb), pay.sc.eq(r.sc),
            pay.level.eq(r.level),
        ]
        if self.p.spans:
            next_pixel, spans = self._span_scanner(m, r)
        else:
            next_pixel, spans = self._pixel_scanner(m, r), None
        with m.FSM(init="SPAN" if spans else "SETUP"):
            if spans:
                self._span_states(m, r, *spans)
            self._pixel_states(m, r, next_pixel)
        return m

    def _scan_registers(self, r) -> None:
        """The scan's registers: o and d of the pixel and of its row's first pixel, the
        column, the row and the pixel number."""
        p, sw = self.p, signed(self.p.word_bits)
        cam = p.cam
        r.o = [Signal(sw, init=cam.o0[i], name=f"o{i}") for i in range(3)]
        r.d = [Signal(sw, init=cam.d0[i], name=f"d{i}") for i in range(3)]
        r.orow = [Signal(sw, init=cam.o0[i], name=f"orow{i}") for i in range(3)]
        r.drow = [Signal(sw, init=cam.d0[i], name=f"drow{i}") for i in range(3)]
        r.col = Signal(range(max(p.width, 2)))
        r.row = Signal(range(max(p.height, 2)))
        r.pix = Signal(self.o.payload.pixel.shape())

    def _setup_stage(self, r) -> None:
        """SETUP's registers (axis, sign, the divider's operands and quotients) and its
        combinational inputs from o and d."""
        p = self.p
        W, F = p.word_bits, p.frac_bits
        sw = signed(W)
        ad = [abs(x) for x in r.d]
        a1 = ad[1] > ad[0]
        amax01 = Mux(a1, ad[1], ad[0])
        r.axis_c = Mux(ad[2] > amax01, 2, Mux(a1, 1, 0))
        r.ax = Signal(2)
        r.sgn = Signal()
        r.divisor = Signal(W)
        r.rb = Signal(W + 2)
        r.rc = Signal(W + 2)
        r.n_div = divide_clocks(p)
        q_bits = r.n_div * DIV_BITS_PER_CLOCK
        r.extra = q_bits - (F + 1)
        r.qb = Signal(q_bits)
        r.qc = Signal(q_bits)
        r.negb = Signal()
        r.negc = Signal()
        r.oa = Signal(sw)
        r.ob = Signal(sw)
        r.oc = Signal(sw)
        r.step_no = Signal(range(r.n_div + 1))
        r.sb = Signal(signed(F + 2))
        r.sc = Signal(signed(F + 2))
        r.eb = Signal(sw)
        r.ec = Signal(sw)
        r.level = Signal(self.o.payload.level.shape())
        r.da_c = _pick(r.d, r.axis_c, None)
        r.db_c = _pick(r.d, r.axis_c, 0)
        r.dc_c = _pick(r.d, r.axis_c, 1)

    def _entry_stage(self, r) -> None:
        """ENTRY's combinational values from the divider: the signed steps and the entry."""
        F = self.p.frac_bits
        qbs = Cat(r.qb[r.extra:], C(0, 1)).as_signed()
        qcs = Cat(r.qc[r.extra:], C(0, 1)).as_signed()
        r.sb_c = Mux(r.negb, -qbs, qbs)
        r.sc_c = Mux(r.negc, -qcs, qcs)
        half = C(1 << (F - 1), F + 1)
        r.eb_c = r.ob - ((r.oa * r.sb_c + half) >> F)
        r.ec_c = r.oc - ((r.oa * r.sc_c + half) >> F)

    def _test_stages(self, r) -> None:
        """TEST1's registers and their combinational inputs (segment end points, cross
        products), and TEST2's decision from them (``hit``) and Delta-d table (``lvl``)."""
        p = self.p
        W, F = p.word_bits, p.frac_bits
        dims = p.dims
        na = Array(C(dims[k] - 1, 8) for k in range(3))[r.ax]
        r.nb = Array(C(dims[IN_PLANE_AXES[k][0]] - 1, 8) for k in range(3))[r.ax]
        r.nc = Array(C(dims[IN_PLANE_AXES[k][1]] - 1, 8) for k in range(3))[r.ax]
        r.one = one = 1 << F
        ha = na * one
        far_b = r.eb + na * r.sb
        far_c = r.ec + na * r.sc
        eye_lo = r.sgn & (r.oa > 0)
        eye_hi = ~r.sgn & (r.oa < ha)
        r.nonempty_c = Mux(r.sgn, r.oa < ha, r.oa > 0)
        ew = W + 2
        r.p0b, r.p0c, r.p1b, r.p1c = (Signal(signed(ew), name=nm)
                                      for nm in ("p0b", "p0c", "p1b", "p1c"))
        pw = 2 * ew + 2
        r.c0 = Signal(signed(pw))
        r.ebhc = Signal(signed(pw))
        r.echb = Signal(signed(pw))
        r.nonempty = Signal()
        r.sq = Signal(unsigned(2 * F + 4))
        r.p0b_c = Mux(eye_lo, r.ob, r.eb)
        r.p0c_c = Mux(eye_lo, r.oc, r.ec)
        r.p1b_c = Mux(eye_hi, r.ob, far_b)
        r.p1c_c = Mux(eye_hi, r.oc, far_c)
        r.e_b_c = r.p1b_c - r.p0b_c
        r.e_c_c = r.p1c_c - r.p0c_c
        # TEST2, from TEST1's registers.
        hb = r.nb * one
        hc = r.nc * one
        p0b, p0c, p1b, p1c, c0 = r.p0b, r.p0c, r.p1b, r.p1c, r.c0
        bbox = ((Mux(p0b < p1b, p0b, p1b) <= hb) & (Mux(p0b > p1b, p0b, p1b) >= 0)
                & (Mux(p0c < p1c, p0c, p1c) <= hc) & (Mux(p0c > p1c, p0c, p1c) >= 0))
        # corners (0,0) (hb,0) (0,hc) (hb,hc)
        crs = [-c0, r.ebhc - c0, -r.echb - c0, r.ebhc - r.echb - c0]
        all_pos = crs[0] > 0
        all_neg = crs[0] < 0
        for cr in crs[1:]:
            all_pos = all_pos & (cr > 0)
            all_neg = all_neg & (cr < 0)
        r.hit = r.nonempty & bbox & ~all_pos & ~all_neg if p.culling else C(1, 1)
        dd2 = r.sq + (1 << (2 * F))
        lvl = C(0, self.o.payload.level.shape().width)
        for t in p.thresholds:
            lvl = lvl + (dd2 >= t)
        r.lvl = lvl

    def _pixel_scanner(self, m, r):
        """``next_pixel()`` of the RDP that visits every pixel: the next column, or the
        next row's first pixel, or DONE after the last."""
        p, cam = self.p, self.p.cam

        def next_pixel():
            """The statements of leaving a pixel: its successor's o and d, or DONE."""
            with m.If(r.col == p.width - 1):
                m.d.sync += r.col.eq(0)
                with m.If(r.row == p.height - 1):
                    m.next = "DONE"
                with m.Else():
                    m.d.sync += r.row.eq(r.row + 1)
                    m.next = "SETUP"
                self._next_row_vectors(m, r, True)
            with m.Else():
                m.d.sync += r.col.eq(r.col + 1)
                m.next = "SETUP"
                for k in range(3):
                    m.d.sync += [r.o[k].eq(r.o[k] + cam.oc[k]), r.d[k].eq(r.d[k] + cam.dc[k])]
            m.d.sync += r.pix.eq(r.pix + 1)

        return next_pixel

    def _next_row_vectors(self, m, r, to_pixel: bool) -> None:
        """Step orow and drow to the next row (and o, d with them when ``to_pixel``: the
        row's first pixel is visited next)."""
        cam = self.p.cam
        for k in range(3):
            if to_pixel:
                m.d.sync += [r.orow[k].eq(r.orow[k] + cam.oq[k]), r.o[k].eq(r.orow[k] + cam.oq[k]),
                             r.drow[k].eq(r.drow[k] + cam.dq[k]), r.d[k].eq(r.drow[k] + cam.dq[k])]
            else:
                m.d.sync += [r.orow[k].eq(r.orow[k] + cam.oq[k]),
                             r.drow[k].eq(r.drow[k] + cam.dq[k])]

    def _span_scanner(self, m, r):
        """The span table and ``next_pixel()`` of the RDP that visits spans only: the next
        column up to the span's last, else the next row's SPAN (or DONE).  Returns
        (next_pixel, (table read port, table column bits, next_row, span_last))."""
        p, cam = self.p, self.p.cam
        w, h = p.width, p.height
        # The span table: per row valid, x_first, x_last (the SCU's, per frame).
        cb = max(1, (w - 1).bit_length())
        init = [0 if e is None else (1 << 2 * cb) | (e[0] << cb) | e[1]
                for e in p.span_table]
        tab = memory.Memory(shape=unsigned(2 * cb + 1), depth=h, init=init)
        m.submodules.spans = tab
        trp = tab.read_port()
        m.d.comb += trp.addr.eq(r.row)
        span_last = Signal(range(max(w, 2)))

        def next_row():
            """The statements of leaving a row: the next row's SPAN (orow, drow stepped),
            or DONE after the last."""
            with m.If(r.row == h - 1):
                m.next = "DONE"
            with m.Else():
                m.d.sync += r.row.eq(r.row + 1)
                m.next = "SPAN"
                self._next_row_vectors(m, r, False)

        def next_pixel():
            """The statements of leaving a pixel: the next column of the span, or the
            next row."""
            with m.If(r.col == span_last):
                next_row()
            with m.Else():
                m.d.sync += [r.col.eq(r.col + 1), r.pix.eq(r.pix + 1)]
                m.next = "SETUP"
                for k in range(3):
                    m.d.sync += [r.o[k].eq(r.o[k] + cam.oc[k]), r.d[k].eq(r.d[k] + cam.dc[k])]

        return next_pixel, (trp, cb, next_row, span_last)

    def _span_states(self, m, r, trp, cb, next_row, span_last) -> None:
        """SPAN (the table read) and SPAN2 (the row's first pixel, or the next row)."""
        p, cam = self.p, self.p.cam
        first = trp.data[cb:2 * cb]
        with m.State("SPAN"):
            m.d.comb += self.span_start.eq(1)
            m.next = "SPAN2"
        with m.State("SPAN2"):
            with m.If(trp.data[2 * cb]):
                m.d.sync += [r.col.eq(first), span_last.eq(trp.data[:cb]),
                             r.pix.eq(r.row * p.width + first)]
                for k in range(3):
                    m.d.sync += [r.o[k].eq(r.orow[k] + first * cam.oc[k]),
                                 r.d[k].eq(r.drow[k] + first * cam.dc[k])]
                m.next = "SETUP"
            with m.Else():
                next_row()

    def _pixel_states(self, m, r, next_pixel) -> None:
        """A pixel's states: SETUP, DIVIDE, ENTRY, TEST1, TEST2, SEND; and DONE."""
        W = self.p.word_bits
        with m.State("SETUP"):
            m.d.comb += self.pixel_start.eq(1)
            da_c, db_c, dc_c = r.da_c, r.db_c, r.dc_c
            m.d.sync += [
                r.ax.eq(r.axis_c), r.sgn.eq(da_c > 0), r.divisor.eq(abs(da_c)),
                r.rb.eq(abs(db_c)), r.rc.eq(abs(dc_c)), r.qb.eq(0), r.qc.eq(0),
                r.negb.eq((db_c >= 0) != (da_c > 0)), r.negc.eq((dc_c >= 0) != (da_c > 0)),
                r.oa.eq(_pick(r.o, r.axis_c, None)), r.ob.eq(_pick(r.o, r.axis_c, 0)),
                r.oc.eq(_pick(r.o, r.axis_c, 1)), r.step_no.eq(0),
            ]
            m.next = "DIVIDE"
        with m.State("DIVIDE"):
            for rem, q in ((r.rb, r.qb), (r.rc, r.qc)):
                rv, qv = rem, q
                for _ in range(DIV_BITS_PER_CLOCK):
                    ge = rv >= r.divisor
                    rv = (Mux(ge, rv - r.divisor, rv) << 1)[:W + 2]
                    qv = Cat(ge, qv[:-1])
                m.d.sync += [rem.eq(rv), q.eq(qv)]
            m.d.sync += r.step_no.eq(r.step_no + 1)
            with m.If(r.step_no == r.n_div - 1):
                m.next = "ENTRY"
        with m.State("ENTRY"):
            m.d.sync += [r.sb.eq(r.sb_c), r.sc.eq(r.sc_c), r.eb.eq(r.eb_c), r.ec.eq(r.ec_c)]
            m.next = "TEST1"
        with m.State("TEST1"):
            m.d.sync += [r.p0b.eq(r.p0b_c), r.p0c.eq(r.p0c_c), r.p1b.eq(r.p1b_c),
                         r.p1c.eq(r.p1c_c),
                         r.c0.eq(r.e_b_c * r.p0c_c - r.e_c_c * r.p0b_c),
                         r.ebhc.eq(r.e_b_c * (r.nc * r.one)),
                         r.echb.eq(r.e_c_c * (r.nb * r.one)),
                         r.nonempty.eq(r.nonempty_c), r.sq.eq(r.sb * r.sb + r.sc * r.sc)]
            m.next = "TEST2"
        with m.State("TEST2"):
            m.d.sync += r.level.eq(r.lvl)
            with m.If(r.hit):
                m.next = "SEND"
            with m.Else():
                next_pixel()
        with m.State("SEND"):
            m.d.comb += self.o.valid.eq(1)
            with m.If(self.o.ready):
                next_pixel()
        with m.State("DONE"):
            m.d.comb += self.scan_end.eq(1)


def _pick(vals, a, idx):
    """vals[a] (``idx`` None) or vals[IN_PLANE_AXES[a][idx]], for the signal ``a`` (an axis)."""
    return Array(vals[IN_PLANE_AXES[k][idx]] if idx is not None else vals[k]
                 for k in range(3))[a]
