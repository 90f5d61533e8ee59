"""The machine: RDP -> [fifo] -> PVM -> [fifo] -> LUT -> [fifo] -> VCP -> [fifo] -> SP,
on one clock, with the configured FIFO depths (``fifo.*``), the LUT and the VCP paced to
the config's intervals and latencies (``pace.Paced``), and the frame's counters.

Ports: the SCU's write ports of the volume banks (``vol_load_*``) and the tables
(``tab_load_*``), the view (``cam``: the 18 camera words o0, oc, oq, d0, dc, dq; ``dims``:
the volume's edges), ``start`` (one clock: the view is taken, the counters cleared, the
frame begins), ``scan_end``, ``done`` (the frame is over: the scan has ended and every ray
sent is stored), the host's read port of the screen (``rd_*``: a word's top bit is the
frame's parity, so a pixel not stored this frame reads as background), and the counters'
read port: ``ctr_sel`` selects counter :data:`Machine.counter_names` [k], ``ctr_data``
gives it (the frame's clocks, then per unit busy, starved, blocked, rays in, rays out
and starved clocks between its first and latest take, then each FIFO's largest
occupancy).  The counters cover the frame's clocks: from the RDP's first (``started``)
to ``done``.
"""

from __future__ import annotations

from amaranth import Array, Module, Signal, signed, unsigned
from amaranth.lib import data, wiring
from amaranth.lib.wiring import In, Out

from .clocks import paced_unit
from .counters import COUNTER_BITS, UNIT_FIELDS, count, fifo_level
from .fifo import Fifo
from .layouts import leaves_layout, pixel_layout, ray_layout, samples_layout
from .lut import Lut
from .pace import Paced
from .pvm import Pvm
from .rdp import Rdp
from .sp import Sp
from .vcp import Vcp, tree_levels, vcp_latency_cycles

__all__ = ["Machine", "UNITS", "FIFOS", "paced_times"]

UNITS = ("rdp", "pvm", "lut", "vcp", "sp")
#: The FIFOs, by the event model's names.
FIFOS = ("rdp->pvm", "pvm->lut", "lut->vcp", "vcp->sp")


def paced_times(p) -> dict:
    """{"lut"/"vcp": (interval, latency, capacity)} in clocks, from the config's times in
    clocks (``p.clocks``): the LUT p x lut_pass and (p - 1) x lut_pass + lut_latency, the
    VCP p x node interval and (p - 1) x node interval + (levels + [p > 1]) x node
    latency (docs/machine-model.md), p = passes."""
    c, P = p.clocks, p.passes
    levels = tree_levels(p) + (1 if P > 1 else 0)
    return {"lut": paced_unit(P * c.lut_pass, (P - 1) * c.lut_pass + c.lut_latency),
            "vcp": paced_unit(P * c.vcp_node_interval,
                              (P - 1) * c.vcp_node_interval + levels * c.vcp_node_latency)}


def always_ready(p) -> dict:
    """Per unit, whether it provably takes an item in every clock one is offered (only
    with ``rtl.retimed``; docs/rtl.md, "Retimed"): the SP at one clock a pixel (its
    ready is ``left <= 1`` of a count that never exceeds 1); the VCP when it is unfolded,
    one clock a node stage and the SP always ready (its gate opens every clock: a ray
    taken leaves exactly its latency later, so no more than its capacity are inside
    unless one leaves; its elastic stages never wait); the LUT likewise at one pass of one
    clock with the VCP always ready.  The PVM and the RDP are never claimed."""
    c, P = p.clocks, p.passes
    t = paced_times(p)
    sp = bool(p.retimed) and c.sp_pixel == 1
    vcp = sp and P == 1 and t["vcp"][0] == 1
    lut = vcp and t["lut"][0] == 1
    return {"rdp": False, "pvm": False, "lut": lut, "vcp": vcp, "sp": sp}


class Machine(wiring.Component):
    """The whole twin for ``p`` (``params.RtlParams``): its five units and four FIFOs, with
    the ports of the module docstring."""

    def __init__(self, p) -> None:
        self.p = p
        pixels = p.width * p.height
        self.rdp, self.pvm, self.sp = Rdp(p), Pvm(p), Sp(p)
        self.lut_core, self.vcp_core = Lut(p), Vcp(p)
        t = paced_times(p)
        self.lut = Paced(self.lut_core, samples_layout(p), leaves_layout(p), *t["lut"],
                         unit_latency=p.passes, name="lut")
        self.vcp = Paced(self.vcp_core, leaves_layout(p), pixel_layout(p), *t["vcp"],
                         unit_latency=vcp_latency_cycles(p), name="vcp")
        self.counter_names = (["cycles"] + [f"{u}.{f}" for u in UNITS for f in UNIT_FIELDS]
                              + [f"{f}.max_occupancy" for f in FIFOS])
        W = p.word_bits
        ports = {"scan_end": Out(1), "done": Out(1), "start": In(1),
                 "cam": In(data.ArrayLayout(signed(W), 18)),
                 "dims": In(data.ArrayLayout(unsigned(8), 3)),
                 "rd_addr": In(range(max(pixels, 2))),
                 "rd_data": Out(3 * p.bits),
                 "ctr_sel": In(range(len(self.counter_names))), "ctr_data": Out(COUNTER_BITS)}
        for unit, pre in ((self.pvm, "vol"), (self.lut_core, "tab")):
            for nm in ("load_en", "load_sel", "load_addr", "load_data"):
                ports[f"{pre}_{nm}"] = In(len(getattr(unit, nm)))
        super().__init__(ports)
        shapes = (ray_layout(p), samples_layout(p), leaves_layout(p), pixel_layout(p))
        self.fifos = [Fifo(s, d) for s, d in zip(shapes, p.fifo_depths)]

    def elaborate(self, platform):
        """The units as submodules, each joined to the next through its FIFO, the host's
        and SCU's ports passed through, the frame's end and the counters."""
        m = Module()
        units = [self.rdp, self.pvm, self.lut, self.vcp, self.sp]
        for name, u in zip(UNITS, units):
            m.submodules[name] = u
        always = always_ready(self.p)
        for k, (f, a, b) in enumerate(zip(self.fifos, units, units[1:])):
            m.submodules[f"fifo_{UNITS[k]}_{UNITS[k + 1]}"] = f
            wiring.connect(m, a.o, f.i)
            if always[UNITS[k + 1]]:
                # b takes an item every clock: the FIFO sees a constant ready (so does
                # a, through the FIFO's pass-through ready), not b's logic.
                m.d.comb += [b.i.valid.eq(f.o.valid), b.i.payload.eq(f.o.payload),
                             f.o.ready.eq(1)]
            else:
                wiring.connect(m, f.o, b.i)
        m.d.comb += [self.scan_end.eq(self.rdp.scan_end), self.sp.rd_addr.eq(self.rd_addr),
                     self.rd_data.eq(self.sp.rd_data), self.rdp.start.eq(self.start),
                     self.sp.start.eq(self.start), self.rdp.cam.eq(self.cam),
                     self.rdp.dims.eq(self.dims), self.pvm.dims.eq(self.rdp.dims_r)]
        for unit, pre in ((self.pvm, "vol"), (self.lut_core, "tab")):
            for nm in ("load_en", "load_sel", "load_addr", "load_data"):
                m.d.comb += getattr(unit, nm).eq(getattr(self, f"{pre}_{nm}"))
        self._counters(m, units)
        return m

    def _counters(self, m, units) -> None:
        """The frame (``run``: from the RDP's first clock to ``done``), its clock count,
        each unit's counters and each FIFO's largest occupancy, on the read port."""
        W = COUNTER_BITS
        sent = Signal(W, name="rays_sent")
        stored = Signal(W, name="rays_stored")
        with m.If(self.rdp.o.valid & self.rdp.o.ready):
            m.d.sync += sent.eq(sent + 1)
        with m.If(self.sp.store):
            m.d.sync += stored.eq(stored + 1)
        done_r = Signal(name="done_r")
        done_now = self.rdp.scan_end & (sent == stored)
        with m.If(done_now):
            m.d.sync += done_r.eq(1)
        with m.If(self.start):
            m.d.sync += [done_r.eq(0), sent.eq(0), stored.eq(0)]
        m.d.comb += self.done.eq(~self.start & (done_r | done_now))
        run = Signal(name="frame_run")
        m.d.comb += run.eq(self.rdp.started & ~self.done)
        cycles = Signal(W, name="frame_clocks")
        with m.If(run):
            m.d.sync += cycles.eq(cycles + 1)
        with m.If(self.start):
            m.d.sync += cycles.eq(0)
        values = [cycles]
        for name, u in zip(UNITS, units):
            c = count(m, run, u.act, name, self.start)
            values += [c[f] for f in UNIT_FIELDS]
        for name, f in zip(FIFOS, self.fifos):
            values.append(fifo_level(m, f, name.replace("->", "_"), self.start))
        m.d.comb += self.ctr_data.eq(Array(values)[self.ctr_sel])
