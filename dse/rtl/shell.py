"""The host bus around the machine for synthesis: the pins a board would give it.

The twin's top module (``top.Machine``) takes its view, its loads and its read addresses
as wide ports (the camera alone is 18 words) so that a simulation drives them in one
clock; as pins those are more than the device has (757 at n = 4, of the CABGA381's
365).  On a board the SCU writes them over a narrow bus, and that is what ``Shell``
is: the machine behind

* a write port (``we``, ``waddr``, ``wdata``, :data:`WORD` bits): every input of the
  machine but ``start`` is a register here, written :data:`WORD` bits a slot
  (:attr:`Shell.write_slots`); a ``*_load_en`` register clears itself after one clock,
  so that a write to it is one load;
* a read port (``raddr``, ``rdata``): every output of the machine but ``done`` and
  ``scan_end``, :data:`WORD` bits a slot (:attr:`Shell.read_slots`), registered;
* ``start``, ``done`` and ``scan_end`` as they are.

The bus's inputs are registered once on their way in, ``rdata`` once on its way out,
so no pin lies on a register-to-register path of the machine.  The machine's logic is
untouched: ``dse.rtl.sim.verilog`` (simulated) is the module ``machine`` inside
``dse.rtl.sim.shell_verilog`` (synthesised), and nothing of it is constant.
"""

from __future__ import annotations

from amaranth import Array, Cat, Module, Signal, Value
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

__all__ = ["Shell", "WORD", "PASSED"]

#: Bits of the host bus's words.
WORD = 16
#: The machine's ports that are pins of the shell as they are.
PASSED = ("start", "done", "scan_end")


class Shell(wiring.Component):
    """``machine`` (a ``top.Machine``) behind the host bus of the module docstring."""

    def __init__(self, machine) -> None:
        self.machine = machine
        members = machine.signature.members
        self.inputs = [(nm, len(Value.cast(getattr(machine, nm))))
                       for nm, mb in members.items() if mb.flow == In and nm not in PASSED]
        self.outputs = [(nm, len(Value.cast(getattr(machine, nm))))
                        for nm, mb in members.items() if mb.flow == Out and nm not in PASSED]
        #: (input, its first bit, bits) of each write slot, in address order.
        self.write_slots = [(nm, lo, min(WORD, w - lo)) for nm, w in self.inputs
                            for lo in range(0, w, WORD)]
        #: (its first bit, bits) of each read slot over the outputs in order, joined.
        total = sum(w for _nm, w in self.outputs)
        self.read_slots = [(lo, min(WORD, total - lo)) for lo in range(0, total, WORD)]
        super().__init__({
            "we": In(1), "waddr": In(range(max(2, len(self.write_slots)))),
            "wdata": In(WORD), "raddr": In(range(max(2, len(self.read_slots)))),
            "rdata": Out(WORD), "start": In(1), "done": Out(1), "scan_end": Out(1)})

    def elaborate(self, platform):
        """The machine, its input registers written through the bus, its outputs read."""
        m = Module()
        mc = m.submodules.machine = self.machine
        we = Signal(name="bus_we")
        waddr = Signal.like(self.waddr, name="bus_waddr")
        wdata = Signal(WORD, name="bus_wdata")
        m.d.sync += [we.eq(self.we), waddr.eq(self.waddr), wdata.eq(self.wdata)]
        regs = {}
        for nm, w in self.inputs:
            regs[nm] = Signal(w, name=f"host_{nm}")
            if nm.endswith("load_en"):
                m.d.sync += regs[nm].eq(0)          # a load is one clock
            m.d.comb += Value.cast(getattr(mc, nm)).eq(regs[nm])
        for k, (nm, lo, w) in enumerate(self.write_slots):
            with m.If(we & (waddr == k)):
                m.d.sync += regs[nm][lo:lo + w].eq(wdata[:w])
        joined = Cat(*[Value.cast(getattr(mc, nm)) for nm, _w in self.outputs])
        words = Array([joined[lo:lo + w] for lo, w in self.read_slots])
        m.d.sync += self.rdata.eq(words[self.raddr])
        m.d.comb += [mc.start.eq(self.start), self.done.eq(mc.done),
                     self.scan_end.eq(mc.scan_end)]
        return m
