"""The reproduction's "What the machine would cost": its data and its table, by hand."""

from __future__ import annotations

import pytest

import dse.report.reproduce.cost as cost
from dse.config.machine import MachineConfig
from dse.report.document import Document, to_markdown
from dse.report.reproduce.run import STEPS, _variant_maker


@pytest.fixture(scope="module")
def small_cost():
    mp = pytest.MonkeyPatch()
    mp.setattr(cost, "SIZES", (128,))
    mp.setattr(cost, "FRONT_NODES", (128, 32))
    mp.setattr(cost, "FRONT_PARTS", (("hm628128-10", 100.0), ("is61wv12816dbll-10", 10.0)))
    try:
        _, variant = _variant_maker(MachineConfig())
        yield cost.compute_cost(None, variant, lambda m: None)
    finally:
        mp.undo()


def test_the_step_is_registered_and_the_designs_cost_what_the_rules_say(small_cost):
    assert ("cost", cost.compute_cost) in STEPS
    by = {x["design"]: x for x in small_cost["table"]}
    tri, today, skew, skew_today, dram, _ = (label for label, _ in cost.DESIGNS)
    # n = 128: 3 x 128 banks of one 128 x 128 plane (16,384 voxels); a 131,072-word x 8
    # chip holds a bank: 384 chips at $30 (1991) = $11,520.
    assert by[tri]["memory_chips"] == 384 and by[tri]["price_usd"] == 384 * 30.0
    assert by[tri]["price_year"] == 1991 and by[tri]["logic_devices"] is None
    # The skewed memory: one copy, 128 modules of 128^3 / 128 voxels: a third of the chips.
    assert by[skew]["memory_chips"] == 128 == by[tri]["memory_chips"] // 3
    # Today's skewed memory: the same 128 chips, and its shifters in the logic: 8 bits x 128
    # modules x 7 stages = 7,168 LUTs on top of the twin's.
    assert by[skew_today]["memory_chips"] == 128 and by[skew_today]["shifter_luts"] == 7168
    assert by[skew]["shifter_luts"] == 7168 and by[tri]["shifter_luts"] == 0
    # 256K x 4 DRAM: two chips side by side for an 8-bit voxel, one deep: 768 at $5.75.
    assert by[dram]["memory_chips"] == 768 and by[dram]["price_usd"] == 768 * 5.75
    # Today's SRAM (16 pins, 131,072 words): one chip a bank, 384, plus ECP5s for the logic.
    assert by[today]["memory_chips"] == 384 and by[today]["logic_devices"] >= 1
    assert by[today]["price_usd"] == 384 * 2.5 + 45.0 * by[today]["logic_devices"]
    # Energy and power: the reads at 0.075 W x 100 ns, the standby over the frame.
    t = by[tri]
    want = t["memory_reads"] * 0.075 * 100e-9 + 384 * 1e-5 * t["frame_time_s"]
    assert t["energy_j"] == pytest.approx(want, rel=1e-12)
    assert t["power_w"] == pytest.approx(want / t["frame_time_s"], rel=1e-12)


def test_the_section_writes_the_table_and_the_front(small_cost):
    doc = Document("r")
    cost.cost_section(doc, {"cost": small_cost}, "svg")
    md = to_markdown(doc)
    assert "## What the machine would cost" in md
    assert "$11,520 (1991)" in md and "| 384 |" in md
    assert len(small_cost["front"]) == 4 and doc.figures()
    # Fewer nodes: slower frames, fewer FPGAs (the fit counts per node), a lower price.
    f = {(p["part"], p["nodes"]): p for p in small_cost["front"]}
    slow, fast = f[("hm628128-10", 32)], f[("hm628128-10", 128)]
    assert slow["frame_time_s"] > fast["frame_time_s"] and slow["price_usd"] <= fast["price_usd"]


def test_no_cost_data_no_section():
    doc = Document("r")
    cost.cost_section(doc, {}, "svg")
    assert "What the machine would cost" not in to_markdown(doc)
