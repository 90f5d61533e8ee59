"""The regimes (dse/rtl/regimes.py) at n = 8 on small screens: in each, the twin's cycles,
counters and image are the model's and the emulator's, and the bottleneck the model names
is the one the counters show and the one the regime is built to have."""

from __future__ import annotations

import pytest

from dse.rtl.regimes import REGIMES, regime_entry, regime_overrides


@pytest.mark.parametrize("interpolation", ["discrete", "continuous"])
@pytest.mark.parametrize("name, over, want", REGIMES, ids=[r[2] + str(k) for k, r in
                                                           enumerate(REGIMES)])
def test_regime_at_n8(root_dir, name, over, want, interpolation):
    # 12 x 12 pixels: enough rows with rays that the RDP's span set-ups do not tie with
    # the memory; the tail regime (every pixel a ray of 8 memory clocks) on 6 x 6.
    screen = 6 if "tail" in name else 12
    e = regime_entry(name, over, 8, screen, interpolation, root_dir)
    assert e["cycles"] == e["model_cycles"] and e["units_equal"], e
    assert e["image_max_abs_diff"] == 0
    assert e["bottleneck_model"] == e["bottleneck_rtl"] == want
    assert set(e) == {"name", "n", "interpolation", "overrides", "cycles", "model_cycles",
                      "units_equal", "image_max_abs_diff", "bottleneck_model",
                      "bottleneck_rtl"}


def test_regime_overrides_fold_the_nodes_and_split_continuous_banks():
    over = dict(regime_overrides((("vmu.nodes", "n/4"),), 16, 12, "continuous"))
    assert over["vmu.nodes"] == 4 and over["vmu.split_banks"] is True
    assert over["volume.n"] == 16 and over["screen.width"] == over["screen.height"] == 12
