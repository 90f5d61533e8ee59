"""``rtl.retimed``: the twin built for its clock (docs/rtl.md, "Retimed").  The RDP's
box test has its cross products in a register stage of their own and a two-entry buffer
before its sequencer; a unit that provably takes an item every clock gives the unit in
front of it a constant ready.  The frame, every ray's clock, the counters, the image and
the model's clocks stay; only the start-up grows, and the hardware is another design."""

from __future__ import annotations

import re

import numpy as np
import pytest

from dse.rtl.rdp import pipeline_depth
from dse.rtl.run import verilog_sha256
from dse.rtl.sim import simulate_frame, verilog
from dse.rtl.top import always_ready

BASE = [("volume.n", 8), ("screen.width", 8), ("screen.height", 8)]
OFF = [("rdp.culling", False)]
ONE = [("fifo.rdp_pvm", 1), ("fifo.pvm_lut", 1), ("fifo.lut_vcp", 1), ("fifo.vcp_sp", 1)]

#: (name, --set values, the units claimed always ready).
CASES = [
    ("pixels", [], {"lut", "vcp", "sp"}),
    ("spans", [("rdp.cull_mode", "spans")], {"lut", "vcp", "sp"}),
    # Folded nodes: the VCP takes a ray in 4 passes, so only the SP is claimed.
    ("folded, culling off", OFF + [("vmu.nodes", 2)], {"sp"}),
    ("1-ray FIFOs, culling off", OFF + ONE, {"lut", "vcp", "sp"}),
    # A slow SP (3 clocks a pixel) back-pressures the tree: nothing is claimed.
    ("slow SP, 1-ray FIFOs", OFF + ONE + [("sp.pixel_ns", 150)], set()),
    # A LUT of 2 clocks a pass: the VCP and the SP are, the LUT is not.
    ("slow LUT", OFF + [("lut.latency_ns", 100)], {"vcp", "sp"}),
    ("2-stage VCP nodes", OFF + [("vcp.node_pipeline_stages", 2),
                                 ("vcp.node_latency_ns", 100)], {"lut", "vcp", "sp"}),
]


@pytest.mark.parametrize("name,over,claimed", CASES, ids=[c[0] for c in CASES])
def test_retimed_keeps_every_clock_of_the_frame(twin, model_clocks, name, over, claimed):
    cfg, scene, path, emu, p = twin("rtl-blobs", BASE + over)
    cfg2, _s, _p, _e, p2 = twin("rtl-blobs", BASE + over + [("rtl.retimed", True)])
    assert {u for u, v in always_ready(p2).items() if v} == claimed
    assert not any(always_ready(p).values())
    base, cut = simulate_frame(p), simulate_frame(p2)
    # The same rays at the same clocks, the same counters and the same image ...
    assert cut.rays == base.rays > 0
    assert cut.cycles == base.cycles == model_clocks(cfg2, scene, path, cut)
    assert cut.traces == base.traces and cut.units == base.units
    assert cut.fifos == base.fifos
    image = np.rint(emu.render().rgb * p.scale).astype(np.int64)
    assert np.array_equal(cut.image_words, image)
    # ... and a longer start-up: one stage more (D = ceil(17 / 4) + 4 = 9 at F = 16,
    # then 10) and the buffer's clock.  By pixels the start-up is the pipeline's fill,
    # D (+ 1); by spans the pre-pass's 64 pixels cross it, then the frame's first item:
    # W H + 2 (D + 1) + 1.
    assert (pipeline_depth(p), pipeline_depth(p2)) == (9, 10)
    spans = dict(over).get("rdp.cull_mode") == "spans"
    start_up = (lambda d: 64 + 2 * d + 1) if spans else (lambda d: d)
    assert (base.fill_clocks, cut.fill_clocks) == (start_up(9), start_up(11))


def test_retimed_is_another_design_with_its_registers(twin):
    over = [("volume.n", 4), ("screen.width", 4), ("screen.height", 4)]
    *_, p = twin("rtl-parallel", over)
    *_, p2 = twin("rtl-parallel", over + [("rtl.retimed", True)])
    a, b = verilog(p), verilog(p2)
    assert verilog_sha256(a) != verilog_sha256(b)
    # TEST1 registers the segment's direction (e_b = p1b - p0b: W + 3 bits), CROSS the
    # cross product c0 (2W + 6 bits), which without the stage TEST1 registers; the
    # buffer holds two items (its count: 2 bits) of the last stage's fields.
    W = p.word_bits
    assert re.search(rf"reg signed \[{W + 2}:0\] test1_e_b\b", b)
    assert re.search(rf"reg signed \[{2 * W + 5}:0\] cross_c0\b", b)
    assert "test1_c0" not in b and "cross_c0" not in a
    assert re.search(rf"reg signed \[{2 * W + 5}:0\] test1_c0\b", a)
    for k in (0, 1):
        assert re.search(rf"reg \[1:0\] buf{k}_kind\b", b)
    assert re.search(r"reg \[1:0\] buf_count\b", b) and "buf_count" not in a
