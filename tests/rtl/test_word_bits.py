"""Words up to 16 bits in the twin (lut.output_bits, vcp.datapath_bits): the image is the
emulator's word for word and the cycles the model's (the node's rounding: test_twin.py
exhaustively to 12 bits, ``python -m dse.bench.rtl --rounding`` to 16, docs/rtl.md's proof)."""

from __future__ import annotations

import numpy as np
import pytest

from dse.rtl.sim import simulate_frame



@pytest.mark.parametrize("lut_bits, vcp_bits", [(16, 16), (12, 16), (16, 11), (2, 2)])
def test_wide_words_keep_the_image_and_the_cycles(twin, model_clocks, lut_bits, vcp_bits):
    cfg, scene, path, emu, p = twin("rtl-parallel", [
        ("volume.n", 4), ("screen.width", 8), ("screen.height", 6),
        ("lut.output_bits", lut_bits), ("vcp.datapath_bits", vcp_bits)])
    assert p.bits == vcp_bits and p.scale == (1 << vcp_bits) - 1
    frame = simulate_frame(p)
    image = emu.render()
    words = np.rint(image.rgb * p.scale).astype(np.int64)
    assert np.array_equal(frame.image_words, words) and words.max() > 0
    mc = model_clocks(cfg, scene, path, frame)
    assert frame.cycles == mc
