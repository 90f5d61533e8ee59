"""Transfer functions to LUT tables (``dse.render.transfer``): transparency at the integer
values, and the Delta-d tables' bins."""

from __future__ import annotations

import numpy as np
import pytest

from dse.render.transfer import (SQRT3, build_transfer, delta_d_level_index,
                                 delta_d_level_values)


def test_lut_holds_transparency_at_integer_values(small_scene):
    t = build_transfer(small_scene(transfer={"color": [[0, 0, 0, 0], [100, 1, 0.5, 0]],
                                             "opacity": [[50, 0.0], [150, 0.5]]}).transfer)
    assert t.transparency[0] == 1.0 and t.transparency[100] == 0.75
    assert t.transparency[255] == 0.5 and t.color[50, 0] == 0.5 and t.color[200, 1] == 0.5
    assert t.zero_is_null and t.null_alpha[50] and not t.null_alpha[51]


def test_delta_d_tables_are_bin_centres_over_1_to_sqrt3():
    assert delta_d_level_values(1)[0] == pytest.approx((1 + SQRT3) / 2)
    v = delta_d_level_values(4)
    assert np.allclose(np.diff(v), (SQRT3 - 1) / 4)
    idx = delta_d_level_index(np.array([1.0, 1.1829, 1.1831, SQRT3, SQRT3 + 1e-12]), 4)
    assert list(idx) == [0, 0, 1, 3, 3]
