"""The RDP: scans the screen, sets up each pixel's ray in fixed point, sends those that
meet the volume (the arithmetic of ``dse.geometry.rdpfixed``, bit for bit).

Three parts, joined by elastic registers (a register loads when it is empty or its item
moves on):

* the **feeder** walks the screen in scan order and offers one item a clock: a pixel
  (its o, d and number), and with culling by spans a row mark before each row (the
  row's span table entry is read in the mark's clock and positions o, d on x_first in
  the next), and an end mark after the last;
* the **test pipeline** computes each pixel's ray in D = ceil((F+1)/4) + 4 stages, one
  pixel a clock: SETUP (principal axis, sign, the divider's operands), ceil((F+1)/4)
  DIVIDE stages (a restoring division, four quotient bits a stage), ENTRY
  (s = +-quotient, e = o_b - round(o_a s / 2^F)), TEST1 (segment end points and cross
  products) and TEST2 (bounding boxes, corner signs, the Delta-d table: hit or not);
  with ``rtl.retimed`` TEST1's cross products are a stage of their own, CROSS
  (D + 1 stages: TEST1's two products in series, n_a s then the cross product, were the
  longest path of the span-culling design);
* with ``rtl.retimed``, a **buffer** of two items between the pipeline's last stage and
  the sequencer: the pipeline moves on when the buffer has room (a register's state), no
  longer when the sequencer takes its item, so the ready of the FIFO behind the RDP ends
  at the sequencer instead of running back through every stage to the feeder.  The
  sequencer still finds its next item waiting (the pipeline delivers one a clock, the
  sequencer takes at most one), so only the start-up grows, by the buffer's clock;
* the **sequencer** takes the items from the pipeline's last stage in order and spends
  the config's times on them, as the event model's RDP does (one set-up register): a
  tested pixel T = ``rdp.pixel_test_ns`` clocks, then, when it hits, S =
  ``rdp.ray_setup_ns`` clocks with the ray offered in the last (and held there while
  the FIFO is full); a row mark U = ``rdp.span_setup_ns`` clocks; with culling by spans
  or without culling a pixel costs no test, only its S.  The end mark ends the scan
  (``scan_end``).

The feeder needs 1 clock a pixel and 2 a row, never more than the sequencer spends on
them (T, S >= 1 and U >= 2: ``clocks.MIN_SPAN_SETUP_CLOCKS``), so once the first item has
crossed the pipeline the sequencer never waits on it.  The frame's clock 0 is the
sequencer's first clock (``started``): the D clocks in which the pipeline fills after
reset are the RDP's start-up, outside the frame, as the SCU's camera load is (the event
model has neither).  ``rdp_extra`` (tests only, never from a config) idles the sequencer
that many clocks before each ray: a deliberately broken twin.
"""

from __future__ import annotations

from amaranth import Array, C, Cat, Module, Mux, Signal, signed, unsigned
from amaranth.lib import data, memory, stream, wiring
from amaranth.lib.wiring import In, Out

from ..geometry.raysetup import IN_PLANE_AXES
from .counters import activity
from .layouts import ray_layout

__all__ = ["Rdp", "pipeline_depth", "divide_clocks", "KIND_PIXEL", "KIND_ROW", "KIND_END"]

#: Quotient bits the divider produces per stage (a chain of that many subtract-compares).
DIV_BITS_PER_CLOCK = 4
#: The items the feeder sends down the pipeline.
KIND_PIXEL, KIND_ROW, KIND_END = 0, 1, 2
#: The feeder's states.
PIX, ROW, FIRST, END, STOP, PRE, PREWAIT, IDLE = range(8)


def divide_clocks(p) -> int:
    """Stages of the divider: ceil((F + 1) / 4) for the F + 1 quotient bits of a step."""
    return -(-(p.frac_bits + 1) // DIV_BITS_PER_CLOCK)


def pipeline_depth(p) -> int:
    """Stages of the test pipeline: SETUP, the divider, ENTRY, TEST1, (CROSS,) TEST2."""
    return divide_clocks(p) + 4 + bool(p.retimed)


class Rdp(wiring.Component):
    """The RDP of the twin ``p`` (``params.RtlParams``): stream port ``o`` (the rays),
    ``started`` (the sequencer works: the frame has begun) and ``scan_end``."""

    def __init__(self, p) -> None:
        self.p = p
        W = p.word_bits
        super().__init__({"o": Out(stream.Signature(ray_layout(p))),
                          "started": Out(1), "scan_end": Out(1), "start": In(1),
                          "cam": In(data.ArrayLayout(signed(W), 18)),
                          "dims": In(data.ArrayLayout(unsigned(8), 3)),
                          "dims_r": Out(data.ArrayLayout(unsigned(8), 3))})
        self.act = activity("rdp")

    def elaborate(self, platform):
        """The feeder, the test pipeline's stages and the sequencer."""
        m = Module()
        p = self.p
        W, F = p.word_bits, p.frac_bits
        self._comb = []
        self._shapes = {
            "kind": unsigned(2), "pix": self.o.payload.pixel.shape(), "ax": unsigned(2),
            "sgn": unsigned(1), "divisor": unsigned(W), "rb": unsigned(W + 2),
            "rc": unsigned(W + 2), "qb": unsigned(divide_clocks(p) * DIV_BITS_PER_CLOCK),
            "qc": unsigned(divide_clocks(p) * DIV_BITS_PER_CLOCK), "negb": unsigned(1),
            "negc": unsigned(1), "oa": signed(W), "ob": signed(W), "oc": signed(W),
            "sb": signed(F + 2), "sc": signed(F + 2), "eb": signed(W), "ec": signed(W),
            "p0b": signed(W + 2), "p0c": signed(W + 2), "p1b": signed(W + 2),
            "p1c": signed(W + 2), "c0": signed(2 * W + 6), "ebhc": signed(2 * W + 6),
            "echb": signed(2 * W + 6), "nonempty": unsigned(1),
            "e_b": signed(W + 3), "e_c": signed(W + 3),
            "sq": unsigned(2 * F + 4), "hit": unsigned(1),
            "level": self.o.payload.level.shape(), "pre": unsigned(1),
            "col": unsigned(max(1, (p.width - 1).bit_length()))}
        self._carried = ("kind", "pix", "pre") + (("col",) if p.spans else ())
        item = self._feeder_item(m)
        self._camera(m, item)
        stages = [("setup", self._setup(item))]
        for k in range(divide_clocks(p)):
            stages.append((f"div{k}", None))
        stages += [("entry", None), ("test1", None),
                   *([("cross", None)] if p.retimed else []), ("test2", None)]
        regs = []
        prev = item
        for name, vals in stages:
            if vals is None:
                vals = getattr(self, "_" + name.rstrip("0123456789"))(prev)
            r = {k: Signal(self._shapes[k], name=f"{name}_{k}") for k in vals}
            r["v"] = Signal(name=f"{name}_v")
            regs.append((r, vals, prev))
            prev = r
        for sig, val in self._comb:
            m.d.comb += sig.eq(val)
        if p.spans:
            tab = memory.Memory(shape=unsigned(2 * self._shapes["col"].width + 1),
                                depth=p.height, init=[])
            m.submodules.spans = tab
            self._span_rp, self._span_wp = tab.read_port(), tab.write_port()
        if p.retimed:
            head, buf = self._buffer_regs(prev)
            pop = self._sequencer(m, head)
            nxt = self._buffer(m, prev, buf, pop)
        else:
            pop = self._sequencer(m, prev)
            nxt = pop
        # A stage loads when it is empty or its item moves on (the last: is popped, or
        # with the buffer: the buffer has room).
        readies = []
        for r, _vals, _src in reversed(regs):
            nxt = ~r["v"] | nxt
            readies.append(nxt)
        readies = readies[::-1]
        feed_ready = Signal()
        m.d.comb += feed_ready.eq(nxt)
        for (r, vals, src), rdy in zip(regs, readies):
            with m.If(rdy):
                m.d.sync += [r["v"].eq(src["v"])] + [r[k].eq(v) for k, v in vals.items()]
            with m.If(self.start):
                m.d.sync += r["v"].eq(0)
        self._feeder(m, item, feed_ready)
        return m

    # The buffer (rtl.retimed) ----------------------------------------------------------

    def _buffer_regs(self, last) -> tuple:
        """The buffer's two entries and count, and the head the sequencer sees: entry 0,
        valid while the buffer holds an item."""
        keys = [k for k in last if k != "v"]
        e0 = {k: Signal(self._shapes[k], name=f"buf0_{k}") for k in keys}
        e1 = {k: Signal(self._shapes[k], name=f"buf1_{k}") for k in keys}
        count = Signal(range(3), name="buf_count")
        head = dict(e0, v=Signal(name="buf_v"))
        return head, (e0, e1, count, head["v"])

    def _buffer(self, m, last, buf, pop):
        """The buffer's clock: the pipeline's last stage ``last`` moves in while it has room,
        the sequencer's ``pop`` takes entry 0.  Returns its room (a function of its count
        register only): the ready the pipeline's last stage sees."""
        e0, e1, count, hv = buf
        room = count != 2
        push = last["v"] & room
        m.d.comb += hv.eq(count != 0)
        src = {k: last[k] for k in e0}
        with m.If(pop):
            with m.If(count == 2):
                m.d.sync += [e0[k].eq(e1[k]) for k in e0]
            with m.Elif(push):
                m.d.sync += [e0[k].eq(src[k]) for k in e0]
        with m.Elif(push & (count == 0)):
            m.d.sync += [e0[k].eq(src[k]) for k in e0]
        with m.If(push & ~pop & (count == 1)):
            m.d.sync += [e1[k].eq(src[k]) for k in e0]
        m.d.sync += count.eq(count + push - pop)
        with m.If(self.start):
            m.d.sync += count.eq(0)
        return room

    # The feeder -------------------------------------------------------------------

    def _feeder_item(self, m) -> dict:
        """The feeder's registers (o, d and the pixel number it offers, its row's first
        pixel's o and d, the column and row) and its item: {v, kind, pix, pre, col, o, d}."""
        p, sw = self.p, signed(self.p.word_bits)
        f = {"o": [Signal(sw, name=f"o{i}") for i in range(3)],
             "d": [Signal(sw, name=f"d{i}") for i in range(3)],
             "orow": [Signal(sw, name=f"orow{i}") for i in range(3)],
             "drow": [Signal(sw, name=f"drow{i}") for i in range(3)],
             "col": Signal(self._shapes["col"], name="col"),
             "row": Signal(range(max(p.height, 2)), name="row"),
             "pix": Signal(self._shapes["pix"], name="pix"),
             "state": Signal(3, init=IDLE, name="feed_state"),
             "v": Signal(name="feed_v"), "kind": Signal(2, name="feed_kind"),
             "pre": Signal(name="feed_pre")}
        return f

    def _camera(self, m, f) -> None:
        """The camera and the volume's edges, registered from the ports at ``start``;
        ``start`` also puts the feeder on the first pixel (the span pre-pass first when
        the RDP culls by spans)."""
        W = self.p.word_bits
        self._cam_r = [Signal(signed(W), name=f"cam{k}") for k in range(18)]
        self._dims_r = [Signal(8, name=f"dims{k}") for k in range(3)]
        m.d.comb += [self.dims_r[k].eq(self._dims_r[k]) for k in range(3)]
        with m.If(self.start):
            m.d.sync += [r.eq(self.cam[k]) for k, r in enumerate(self._cam_r)]
            m.d.sync += [r.eq(self.dims[k]) for k, r in enumerate(self._dims_r)]
            self._first_pixel(m, f, self.cam)
            m.d.sync += f["state"].eq(PRE if self.p.spans else PIX)

    def _vec(self, which: str, k: int):
        """Component k of camera vector ``which`` (o0, oc, oq, d0, dc, dq), registered."""
        return self._cam_r[3 * ("o0", "oc", "oq", "d0", "dc", "dq").index(which) + k]

    def _first_pixel(self, m, f, cam) -> None:
        """Put the feeder on pixel (0, 0) of camera ``cam`` (18 words: o0, oc, oq, d0, dc,
        dq)."""
        for k in range(3):
            m.d.sync += [f["o"][k].eq(cam[k]), f["orow"][k].eq(cam[k]),
                         f["d"][k].eq(cam[9 + k]), f["drow"][k].eq(cam[9 + k])]
        m.d.sync += [f["col"].eq(0), f["row"].eq(0), f["pix"].eq(0)]

    def _feeder(self, m, f, accept_ready) -> None:
        """The feeder's walk: pixel by pixel (testing, or without culling), or, culling
        by spans, a pre-pass over every pixel that fills the span table (``_pre_pass``),
        then row mark, span positioning and the span's pixels; then the end mark."""
        p = self.p
        w, h = p.width, p.height
        st = f["state"]
        take = f["v"] & accept_ready
        m.d.comb += [f["v"].eq((st == PIX) | (st == ROW) | (st == END) | (st == PRE)),
                     f["pre"].eq(st == PRE),
                     f["kind"].eq(Mux(st == ROW, KIND_ROW,
                                      Mux(st == END, KIND_END, KIND_PIXEL)))]

        def step_col():
            m.d.sync += [f["col"].eq(f["col"] + 1), f["pix"].eq(f["pix"] + 1)]
            for k in range(3):
                m.d.sync += [f["o"][k].eq(f["o"][k] + self._vec("oc", k)),
                             f["d"][k].eq(f["d"][k] + self._vec("dc", k))]

        def next_row(to_pixel: bool, last_state):
            with m.If(f["row"] == h - 1):
                m.d.sync += st.eq(last_state)
            with m.Else():
                m.d.sync += [f["row"].eq(f["row"] + 1), st.eq(PIX if to_pixel else ROW)]
                if to_pixel:
                    m.d.sync += [f["col"].eq(0), f["pix"].eq(f["pix"] + 1)]
                for k in range(3):
                    nxt_o = f["orow"][k] + self._vec("oq", k)
                    nxt_d = f["drow"][k] + self._vec("dq", k)
                    m.d.sync += [f["orow"][k].eq(nxt_o), f["drow"][k].eq(nxt_d)]
                    if to_pixel:
                        m.d.sync += [f["o"][k].eq(nxt_o), f["d"][k].eq(nxt_d)]

        with m.If(take & (st == END)):
            m.d.sync += st.eq(STOP)
        if not p.spans:
            with m.If(take & (st == PIX)):
                with m.If(f["col"] == w - 1):
                    next_row(True, END)
                with m.Else():
                    step_col()
            return
        with m.If(take & (st == PRE)):
            with m.If(f["col"] == w - 1):
                with m.If(f["row"] == h - 1):
                    m.d.sync += st.eq(PREWAIT)
                with m.Else():
                    next_row(True, PREWAIT)
                    m.d.sync += st.eq(PRE)
            with m.Else():
                step_col()
        cb = self._shapes["col"].width
        trp = self._span_rp
        m.d.comb += trp.addr.eq(f["row"])
        with m.If((st == PREWAIT) & self._pre_done):
            self._first_pixel(m, f, [self._cam_r[k] for k in range(18)])
            m.d.sync += st.eq(ROW)
        span_last = Signal(range(max(w, 2)))
        first = trp.data[cb:2 * cb]
        with m.If(take & (st == ROW)):
            m.d.sync += st.eq(FIRST)
        with m.If(st == FIRST):
            with m.If(trp.data[2 * cb]):
                m.d.sync += [f["col"].eq(first), span_last.eq(trp.data[:cb]),
                             f["pix"].eq(f["row"] * w + first), st.eq(PIX)]
                for k in range(3):
                    m.d.sync += [f["o"][k].eq(f["orow"][k] + first * self._vec("oc", k)),
                                 f["d"][k].eq(f["drow"][k] + first * self._vec("dc", k))]
            with m.Else():
                next_row(False, END)
        with m.If(take & (st == PIX)):
            with m.If(f["col"] == span_last):
                next_row(False, END)
            with m.Else():
                step_col()

    def _pre_pass(self, m, h, pop) -> None:
        """The span pre-pass at the pipeline's last stage ``h``: per row, the first and
        last column whose ray hits, written to the span table at the row's last pixel
        (valid, x_first, x_last); ``_pre_done`` once the last row is written."""
        p = self.p
        cb = self._shapes["col"].width
        seen = Signal(name="pre_seen")
        lo = Signal(cb, name="pre_first")
        hi = Signal(cb, name="pre_last")
        row = Signal(range(max(p.height, 2)), name="pre_row")
        done = Signal(name="pre_done_r")
        self._pre_done = done
        item = h["v"] & h["pre"]
        hit = item & h["hit"]
        first = Mux(seen, lo, h["col"])
        last = Mux(hit, h["col"], hi)
        valid = seen | hit
        wp = self._span_wp
        row_end = item & (h["col"] == p.width - 1)
        m.d.comb += [wp.addr.eq(row), wp.data.eq(Cat(last, first, valid)), wp.en.eq(row_end)]
        with m.If(hit):
            m.d.sync += [hi.eq(h["col"]), seen.eq(1)]
            with m.If(~seen):
                m.d.sync += lo.eq(h["col"])
        with m.If(row_end):
            m.d.sync += [seen.eq(0), row.eq(row + 1)]
            with m.If(row == p.height - 1):
                m.d.sync += done.eq(1)
        with m.If(self.start):
            m.d.sync += [seen.eq(0), row.eq(0), done.eq(0)]

    # The test pipeline's stages: each returns its registers' next values -----------

    def _setup(self, f) -> dict:
        """SETUP: the principal axis, sign and the divider's operands from o and d."""
        ad = [abs(x) for x in f["d"]]
        a1 = ad[1] > ad[0]
        amax01 = Mux(a1, ad[1], ad[0])
        axis = Mux(ad[2] > amax01, 2, Mux(a1, 1, 0))
        da, db, dc = _pick(f["d"], axis, None), _pick(f["d"], axis, 0), _pick(f["d"], axis, 1)
        return {**{k: f[k] for k in self._carried}, "ax": axis, "sgn": da > 0,
                "divisor": abs(da), "rb": abs(db), "rc": abs(dc), "qb": 0, "qc": 0,
                "negb": (db >= 0) != (da > 0), "negc": (dc >= 0) != (da > 0),
                "oa": _pick(f["o"], axis, None), "ob": _pick(f["o"], axis, 0),
                "oc": _pick(f["o"], axis, 1)}

    def _div(self, r) -> dict:
        """DIVIDE: four more quotient bits of s_b and s_c."""
        W = self.p.word_bits
        out = {k: r[k] for k in self._carried + ("ax", "sgn", "divisor", "negb", "negc",
                                                 "oa", "ob", "oc")}
        for rem, q in (("rb", "qb"), ("rc", "qc")):
            rv, qv = r[rem], r[q]
            for _ in range(DIV_BITS_PER_CLOCK):
                ge = rv >= r["divisor"]
                rv = (Mux(ge, rv - r["divisor"], rv) << 1)[:W + 2]
                qv = Cat(ge, qv[:-1])
            out[rem], out[q] = rv, qv
        return out

    def _entry(self, r) -> dict:
        """ENTRY: the signed steps and the entry on plane 0."""
        p = self.p
        F = p.frac_bits
        extra = divide_clocks(p) * DIV_BITS_PER_CLOCK - (F + 1)
        qbs = Cat(r["qb"][extra:], C(0, 1)).as_signed()
        qcs = Cat(r["qc"][extra:], C(0, 1)).as_signed()
        sb = Mux(r["negb"], -qbs, qbs)
        sc = Mux(r["negc"], -qcs, qcs)
        half = C(1 << (F - 1), F + 1)
        sbv = Signal(signed(F + 2), name="sb_c")
        scv = Signal(signed(F + 2), name="sc_c")
        self._comb.append((sbv, sb))
        self._comb.append((scv, sc))
        return {**{k: r[k] for k in self._carried}, "ax": r["ax"], "sgn": r["sgn"],
                "oa": r["oa"], "ob": r["ob"], "oc": r["oc"], "sb": sbv, "sc": scv,
                "eb": r["ob"] - ((r["oa"] * sbv + half) >> F),
                "ec": r["oc"] - ((r["oa"] * scv + half) >> F)}

    def _dims(self, ax):
        """(n_a - 1, n_b - 1, n_c - 1) of axis ``ax`` (a signal), from the volume's edges
        loaded at the frame's start."""
        d = self._dims_r
        na = Array(d[k] - 1 for k in range(3))[ax]
        nb = Array(d[IN_PLANE_AXES[k][0]] - 1 for k in range(3))[ax]
        nc = Array(d[IN_PLANE_AXES[k][1]] - 1 for k in range(3))[ax]
        return na, nb, nc

    def _test(self, r) -> dict:
        """TEST1 (from ENTRY) or TEST2 (from TEST1), told apart by the fields of ``r``."""
        return self._test2(r) if "c0" in r else self._test1(r)

    def _test1(self, r) -> dict:
        """TEST1: the segment's end points and the cross products."""
        one = 1 << self.p.frac_bits
        na, nb, nc = self._dims(r["ax"])
        oa, ob, oc, eb, ec, sb, sc, sgn = (r[k] for k in ("oa", "ob", "oc", "eb", "ec", "sb",
                                                           "sc", "sgn"))
        ha = na * one
        eye_lo = sgn & (oa > 0)
        eye_hi = ~sgn & (oa < ha)
        p0b, p0c = Mux(eye_lo, ob, eb), Mux(eye_lo, oc, ec)
        p1b, p1c = Mux(eye_hi, ob, eb + na * sb), Mux(eye_hi, oc, ec + na * sc)
        e_b, e_c = p1b - p0b, p1c - p0c
        out = {k: r[k] for k in self._carried + ("ax", "sgn", "oa", "eb", "ec", "sb", "sc")}
        out.update({"p0b": p0b, "p0c": p0c, "p1b": p1b, "p1c": p1c})
        # Retimed, the products are the next stage's (_cross): the segment's direction
        # is registered instead.
        out.update({"e_b": e_b, "e_c": e_c} if self.p.retimed
                   else self._products(e_b, e_c, p0b, p0c, nb, nc))
        out.update({"nonempty": Mux(sgn, oa < ha, oa > 0), "sq": sb * sb + sc * sc})
        return out

    def _products(self, e_b, e_c, p0b, p0c, nb, nc) -> dict:
        """The cross products of the segment's direction (e_b, e_c) with its start
        (c0) and with the box's far edges (ebhc, echb)."""
        one = 1 << self.p.frac_bits
        return {"c0": e_b * p0c - e_c * p0b, "ebhc": e_b * (nc * one),
                "echb": e_c * (nb * one)}

    def _cross(self, r) -> dict:
        """CROSS (``rtl.retimed``): TEST1's cross products, a stage of their own."""
        _na, nb, nc = self._dims(r["ax"])
        out = {k: r[k] for k in r if k not in ("v", "e_b", "e_c", "nonempty", "sq")}
        out.update(self._products(r["e_b"], r["e_c"], r["p0b"], r["p0c"], nb, nc))
        out.update({"nonempty": r["nonempty"], "sq": r["sq"]})
        return out

    def _test2(self, r) -> dict:
        """TEST2: the bounding boxes, the corners' signs and the Delta-d table."""
        p = self.p
        F = p.frac_bits
        one = 1 << F
        _na, nb, nc = self._dims(r["ax"])
        hb, hc = nb * one, nc * one
        p0b, p0c, p1b, p1c, c0 = (r[k] for k in ("p0b", "p0c", "p1b", "p1c", "c0"))
        bbox = ((Mux(p0b < p1b, p0b, p1b) <= hb) & (Mux(p0b > p1b, p0b, p1b) >= 0)
                & (Mux(p0c < p1c, p0c, p1c) <= hc) & (Mux(p0c > p1c, p0c, p1c) >= 0))
        crs = [-c0, r["ebhc"] - c0, -r["echb"] - c0, r["ebhc"] - r["echb"] - c0]
        all_pos = crs[0] > 0
        all_neg = crs[0] < 0
        for cr in crs[1:]:
            all_pos = all_pos & (cr > 0)
            all_neg = all_neg & (cr < 0)
        hit = r["nonempty"] & bbox & ~all_pos & ~all_neg if p.culling else C(1, 1)
        dd2 = r["sq"] + (1 << (2 * F))
        lvl = C(0, self._shapes["level"].width)
        for t in p.thresholds:
            lvl = lvl + (dd2 >= t)
        out = {k: r[k] for k in self._carried + ("ax", "sgn", "oa", "eb", "ec", "sb", "sc")}
        out.update({"hit": hit, "level": lvl})
        return out

    # The sequencer ------------------------------------------------------------------

    def _sequencer(self, m, h):
        """The sequencer on the pipeline's last stage ``h``: the config's clocks per item
        (module docstring), the ray offered to ``o``, ``started``, ``scan_end`` and the
        RDP's counters.  Returns the clock's pop (the head item is done)."""
        p = self.p
        ck = p.clocks
        T, S, U, X = ck.pixel_test, ck.ray_setup, ck.span_setup, ck.rdp_extra
        testing = p.culling and not p.spans
        pre = T if testing else 0
        send_at = pre + X + S - 1
        top = max(send_at, U - 1, T - 1)
        tc = Signal(range(top + 1), name="seq_clock")
        pre = h["pre"] if p.spans else C(0, 1)
        if p.spans:
            self._pre_pass(m, h, None)
        hv = h["v"] & ~pre
        is_pix = h["kind"] == KIND_PIXEL
        is_row = h["kind"] == KIND_ROW
        is_end = h["kind"] == KIND_END
        hit = h["hit"]
        offer = hv & is_pix & hit & (tc == send_at)
        o = self.o
        sent = offer & o.ready
        done_pix = (((tc == T - 1) if testing else (tc == pre + X + S - 1)) & ~hit)
        pop = Signal(name="seq_pop")
        m.d.comb += pop.eq((h["v"] & pre)
                           | (hv & ((is_row & (tc == U - 1)) | (is_pix & done_pix) | sent)))
        with m.If(pop):
            m.d.sync += tc.eq(0)
        with m.Elif(hv & ~is_end & ~(is_pix & (tc == send_at)) & (tc != top)):
            m.d.sync += tc.eq(tc + 1)
        pay = o.payload
        m.d.comb += [o.valid.eq(offer), pay.pixel.eq(h["pix"]), pay.axis.eq(h["ax"]),
                     pay.sign.eq(h["sgn"]), pay.oa.eq(h["oa"]), pay.eb.eq(h["eb"]),
                     pay.ec.eq(h["ec"]), pay.sb.eq(h["sb"]), pay.sc.eq(h["sc"]),
                     pay.level.eq(h["level"])]
        started = Signal(name="seq_started")
        ended = Signal(name="seq_ended")
        with m.If(hv):
            m.d.sync += started.eq(1)
        with m.If(hv & is_end):
            m.d.sync += ended.eq(1)
        with m.If(self.start):
            m.d.sync += [started.eq(0), ended.eq(0), tc.eq(0)]
        m.d.comb += [self.started.eq(started | hv), self.scan_end.eq(ended | (hv & is_end))]
        act = self.act
        blocked = offer & ~o.ready
        m.d.comb += [act.busy.eq(hv & ~is_end & ~blocked), act.blocked.eq(blocked),
                     act.starved.eq(0), act.take.eq(pop & is_pix), act.leave.eq(sent)]
        return pop


def _pick(vals, a, idx):
    """vals[a] (``idx`` None) or vals[IN_PLANE_AXES[a][idx]], for the signal ``a`` (an axis)."""
    return Array(vals[IN_PLANE_AXES[k][idx]] if idx is not None else vals[k]
                 for k in range(3))[a]
