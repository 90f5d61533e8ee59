"""The machine: RDP -> [fifo] -> PVM -> [fifo] -> LUT -> [fifo] -> VCP -> [fifo] -> SP,
on one clock, with the configured FIFO depths (``fifo.*``).  Ports: the host's read port
of the screen (``rd_*``), the SCU's write ports of the volume banks (``vol_load_*``) and
the tables (``tab_load_*``), and ``scan_end``."""

from __future__ import annotations

from amaranth import Module
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from .fifo import Fifo
from .layouts import leaves_layout, pixel_layout, ray_layout, samples_layout
from .lut import Lut
from .pvm import Pvm
from .rdp import Rdp
from .sp import Sp
from .vcp import Vcp

__all__ = ["Machine", "UNITS"]

UNITS = ("rdp", "pvm", "lut", "vcp", "sp")


class Machine(wiring.Component):
    """The whole twin for ``p`` (``params.RtlParams``): its five units and four FIFOs, with
    the ports of the module docstring."""

    def __init__(self, p) -> None:
        self.p = p
        pixels = p.width * p.height
        self.rdp, self.pvm, self.lut, self.vcp, self.sp = Rdp(p), Pvm(p), Lut(p), Vcp(p), Sp(p)
        ports = {"scan_end": Out(1), "rd_addr": In(range(max(pixels, 2))),
                 "rd_data": Out(3 * p.bits)}
        for unit, pre in ((self.pvm, "vol"), (self.lut, "tab")):
            for nm in ("load_en", "load_sel", "load_addr", "load_data"):
                ports[f"{pre}_{nm}"] = In(len(getattr(unit, nm)))
        super().__init__(ports)
        shapes = (ray_layout(p), samples_layout(p), leaves_layout(p), pixel_layout(p))
        self.fifos = [Fifo(s, d) for s, d in zip(shapes, p.fifo_depths)]

    def elaborate(self, platform):
        """The units as submodules, each joined to the next through its FIFO, and the
        host's and SCU's ports passed through."""
        m = Module()
        units = [self.rdp, self.pvm, self.lut, self.vcp, self.sp]
        for name, u in zip(UNITS, units):
            m.submodules[name] = u
        for k, (f, a, b) in enumerate(zip(self.fifos, units, units[1:])):
            m.submodules[f"fifo_{UNITS[k]}_{UNITS[k + 1]}"] = f
            wiring.connect(m, a.o, f.i)
            wiring.connect(m, f.o, b.i)
        m.d.comb += [self.scan_end.eq(self.rdp.scan_end), self.sp.rd_addr.eq(self.rd_addr),
                     self.rd_data.eq(self.sp.rd_data)]
        for unit, pre in ((self.pvm, "vol"), (self.lut, "tab")):
            for nm in ("load_en", "load_sel", "load_addr", "load_data"):
                m.d.comb += getattr(unit, nm).eq(getattr(self, f"{pre}_{nm}"))
        return m
