"""The VCP node cut into register stages (vcp.node_pipeline_stages >= 2): the products in
one stage, the rounding and the sum in the next (the rounding and the sum apart with 3),
the same image and the model's cycles."""

from __future__ import annotations

import re

import numpy as np
import pytest

from dse.rtl.sim import simulate_frame, verilog



def _frame(twin, model_clocks, over):
    """(frame, model clocks, params) of rtl-blobs at n = 8 with ``over``; the image checked
    word for word against the emulator's."""
    cfg, scene, path, emu, p = twin("rtl-blobs", [("volume.n", 8), *over])
    frame = simulate_frame(p)
    image = emu.render()
    assert np.array_equal(frame.image_words, np.rint(image.rgb * p.scale).astype(np.int64))
    return frame, model_clocks(cfg, scene, path, frame), p


@pytest.mark.parametrize("stages", [2, 3, 4])
def test_split_nodes_keep_the_image_and_the_models_cycles(twin, model_clocks, stages):
    # Culling off on a 6 x 6 screen: every ray goes through, so the tree's tail shows.
    over = [("rdp.culling", False), ("screen.width", 6), ("screen.height", 6)]
    # A level of S stages takes S clocks (vcp.node_latency_ns = S x 50 ns).
    frame, mc, p = _frame(twin, model_clocks, over + [("vcp.node_pipeline_stages", stages),
                                        ("vcp.node_latency_ns", 50 * stages)])
    base, _mc1, _p = _frame(twin, model_clocks, over)
    assert frame.cycles == mc
    # 3 levels at n = 8: each extra stage a level adds 3 clocks to the frame's tail only.
    assert frame.cycles - base.cycles == 3 * (stages - 1)


def test_two_by_two_frame_by_hand_with_two_stage_nodes(twin, model_clocks):
    # As the one-stage frame of test_twin (13 clocks: the last ray leaves the PVM at 9,
    # LUT 9-10, VCP 2 levels 10-12, SP 12-13) with 2 clocks a level: 13 + 2 = 15.
    cfg, scene, path, emu, p = twin("rtl-parallel", [
        ("volume.n", 4), ("screen.width", 2), ("screen.height", 2), ("rdp.culling", False),
        ("vcp.node_pipeline_stages", 2), ("vcp.node_latency_ns", 100)])
    frame = simulate_frame(p)
    assert frame.rays == 4 and frame.cycles == 15
    assert model_clocks(cfg, scene, path, frame) == 15


def test_the_first_stage_registers_the_products(twin):
    # n = 4, 8-bit words, 3 stages: level 0's first stage holds each node's K_l (8 bits)
    # and its four products (16 bits); the second the rounded words (9 bits).
    *_, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 2), ("screen.height", 2),
                                  ("vcp.node_pipeline_stages", 3),
                                  ("vcp.node_latency_ns", 150)])
    text = verilog(p)
    for reg, w in (("l0s0n0p0", 8), ("l0s0n0p3", 16), ("l0s0n0p6", 16), ("l0s1n0p3", 9)):
        assert re.search(rf"reg \[{w - 1}:0\] {reg}\b", text), reg
