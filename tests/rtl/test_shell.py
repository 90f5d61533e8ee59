"""The host bus synthesis puts around the machine (dse/rtl/shell.py): few pins, every
input of the machine reachable through it, every output readable, loads one clock."""

from __future__ import annotations

from amaranth import Value
from amaranth.hdl import Fragment
from amaranth.sim import Simulator

from dse.rtl.params import design_params
from dse.rtl.shell import PASSED, WORD, Shell
from dse.rtl.synth import _unit, parse_stat
from dse.rtl.top import Machine

#: Pins of the LFE5U-85F's CABGA381 package (nextpnr's TRELLIS_IO count).
DEVICE_PINS = 365


def _shell(twin):
    *_, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 4),
                                   ("screen.height", 4)])
    return Shell(Machine(design_params(p)))


def test_the_shell_has_few_pins_and_slots_for_every_bit(twin):
    sh = _shell(twin)
    mc = sh.machine
    wide = sum(len(Value.cast(getattr(mc, nm))) for nm in mc.signature.members)
    pins = sum(len(Value.cast(getattr(sh, nm))) for nm in sh.signature.members) + 2  # clk, rst
    assert wide > DEVICE_PINS          # the machine's own ports would not fit the package
    assert pins < 64
    # Every input bit but start's is in exactly one write slot; every output bit but
    # done's and scan_end's in one read slot.
    for nm, w in sh.inputs:
        bits = sorted(b for s, lo, k in sh.write_slots if s == nm for b in range(lo, lo + k))
        assert bits == list(range(w)), nm
    outs = sum(w for _nm, w in sh.outputs)
    assert sum(k for _lo, k in sh.read_slots) == outs
    assert all(k <= WORD for *_x, k in sh.write_slots)
    assert {nm for nm, _w in sh.inputs + sh.outputs} | set(PASSED) == set(mc.signature.members)
    Fragment.get(sh, None)             # it elaborates (and is used)


def test_bus_writes_reach_the_machine_and_a_load_is_one_clock(twin):
    sh = _shell(twin)
    mc = sh.machine
    cam_slots = [(k, lo, w) for k, (nm, lo, w) in enumerate(sh.write_slots) if nm == "cam"]
    en_slot = next(k for k, (nm, _lo, _w) in enumerate(sh.write_slots) if nm == "vol_load_en")
    cam_bits = len(Value.cast(mc.cam))
    seen = {}

    async def bench(ctx):
        want = 0
        for k, lo, w in cam_slots:
            word = (0x9A5 * (k + 3)) & ((1 << w) - 1)
            want |= word << lo
            ctx.set(sh.we, 1)
            ctx.set(sh.waddr, k)
            ctx.set(sh.wdata, word)
            await ctx.tick()
        ctx.set(sh.we, 0)
        await ctx.tick()
        await ctx.tick()                  # the bus is registered once on its way in
        seen["cam"] = ctx.get(Value.cast(mc.cam))
        seen["want"] = want
        ctx.set(sh.we, 1)
        ctx.set(sh.waddr, en_slot)
        ctx.set(sh.wdata, 1)
        await ctx.tick()
        ctx.set(sh.we, 0)
        en = []
        for _ in range(4):
            await ctx.tick()
            en.append(ctx.get(mc.vol_load_en))
        seen["en"] = en
        # The counters' read port through the bus: after reset every counter is 0, and
        # ctr_sel written through the bus selects; rdata of a slot holding ctr_data bits.
        seen["rdata"] = ctx.get(sh.rdata)

    sim = Simulator(sh)
    sim.add_clock(1e-8)
    sim.add_testbench(bench)
    sim.run()
    assert seen["cam"] == seen["want"] and cam_bits > WORD
    assert sum(seen["en"]) == 1                      # one write, one load clock
    assert seen["rdata"] == 0


def test_units_are_found_under_the_shell_in_the_yosys_statistics():
    assert _unit("machine_top.machine.rdp") == "rdp"
    assert _unit("machine_top.machine.fifo_rdp_pvm") == "fifo"
    assert _unit("machine.vcp.node0") == "vcp"
    assert _unit("machine_top.machine") is None and _unit("machine_top") is None
    cells = lambda **c: {"num_cells_by_type": c}          # noqa: E731
    stat = {"modules": {
        "\\machine_top": cells(**{"TRELLIS_FF": 40, "machine_top.machine": 1}),
        "\\machine_top.machine": cells(**{"LUT4": 10, "machine_top.machine.rdp": 1,
                                          "machine_top.machine.vcp": 1}),
        "\\machine_top.machine.rdp": cells(LUT4=100, MULT18X18D=2),
        "\\machine_top.machine.vcp": cells(LUT4=7, CCU2C=3)}}
    r = parse_stat(stat)
    assert r["units"]["rdp"] == {"luts": 100, "ffs": 0, "brams": 0, "dsps": 2}
    assert r["units"]["vcp"]["luts"] == 7 + 2 * 3
    assert r["total"] == {"luts": 123, "ffs": 40, "brams": 0, "dsps": 2}
