"""``rtl.rdp_cross_stage``: the RDP's box test with its cross products in a register
stage of their own (the longest path of models/akashi92-ecp5.yaml's design cut in two).
The frame, the image, the counters and the model's clocks stay; only the start-up grows
by the one clock of the new stage, and the hardware is another design."""

from __future__ import annotations

import re

import numpy as np
import pytest

from dse.rtl.rdp import pipeline_depth
from dse.rtl.run import verilog_sha256
from dse.rtl.sim import simulate_frame, verilog


@pytest.mark.parametrize("mode", ["spans", "pixels"])
def test_the_cross_stage_keeps_the_frame_and_adds_one_clock_of_start_up(
        twin, model_clocks, mode):
    over = [("volume.n", 8), ("screen.width", 8), ("screen.height", 8),
            ("rdp.cull_mode", mode)]
    cfg, scene, path, emu, p = twin("rtl-blobs", over)
    cfg2, _s, _p, _e, p2 = twin("rtl-blobs", over + [("rtl.rdp_cross_stage", True)])
    base, cut = simulate_frame(p), simulate_frame(p2)
    # The same rays at the same clocks, the same counters and the same image ...
    assert cut.rays == base.rays > 0
    assert cut.cycles == base.cycles == model_clocks(cfg2, scene, path, cut)
    assert cut.traces == base.traces and cut.units == base.units
    image = np.rint(emu.render().rgb * p.scale).astype(np.int64)
    assert np.array_equal(cut.image_words, image)
    # ... one stage more (D = ceil(17 / 4) + 4 = 9 at F = 16, then 10), so more clocks
    # before the frame: by pixels the start-up is the pipeline's fill, D; by spans the
    # pre-pass's 64 pixels cross it, then the frame's first item, W H + 2 D + 1.
    assert (pipeline_depth(p), pipeline_depth(p2)) == (9, 10)
    start_up = (lambda d: 64 + 2 * d + 1) if mode == "spans" else (lambda d: d)
    assert (base.fill_clocks, cut.fill_clocks) == (start_up(9), start_up(10))


def test_the_cross_stage_is_another_design_with_the_products_registered(twin):
    over = [("volume.n", 4), ("screen.width", 4), ("screen.height", 4)]
    *_, p = twin("rtl-parallel", over)
    *_, p2 = twin("rtl-parallel", over + [("rtl.rdp_cross_stage", True)])
    a, b = verilog(p), verilog(p2)
    assert verilog_sha256(a) != verilog_sha256(b)
    # TEST1 registers the segment's direction (e_b = p1b - p0b: W + 3 bits); CROSS the
    # cross product c0 (2W + 6 bits), which without the stage TEST1 registers.
    W = p.word_bits
    assert re.search(rf"reg signed \[{W + 2}:0\] test1_e_b\b", b)
    assert re.search(rf"reg signed \[{2 * W + 5}:0\] cross_c0\b", b)
    assert "test1_c0" not in b and "cross_c0" not in a
    assert re.search(rf"reg signed \[{2 * W + 5}:0\] test1_c0\b", a)
