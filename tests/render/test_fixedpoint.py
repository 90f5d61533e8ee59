"""LUT and VCP words (``dse.render.fixedpoint``): 0 and 1 exact, rounding to the nearest."""

from __future__ import annotations

import numpy as np

from dse.render.fixedpoint import quantize, word_scale


def test_words_keep_0_and_1_exact_and_round_to_nearest():
    assert word_scale(None) == 0.0 and word_scale(8) == 255.0
    q = quantize(np.array([0.0, 1.0, 0.5, 1 / 255 * 0.49, 1 / 255 * 0.51, 1.2, -0.1]), 8)
    assert list(q) == [0.0, 1.0, 128 / 255, 0.0, 1 / 255, 1.0, 0.0]
    x = np.random.default_rng(0).random(1000)
    for b in (8, 12, 16):
        assert np.max(np.abs(quantize(x, b) - x)) <= 0.5 / (2 ** b - 1) + 1e-15
