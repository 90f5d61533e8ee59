"""The image-error study: its numbers are complete, sane, and move the way they must."""

from __future__ import annotations

import json

import pytest

from dse.render.study import STUDY_SETTINGS, run_image_study, study_markdown


@pytest.fixture(scope="module")
def study():
    return run_image_study()


@pytest.mark.slow
def test_study_covers_every_scene_angle_table_count_and_word_length(study):
    s = STUDY_SETTINGS
    scenes = {v["scene"] for v in study["views"]}
    assert len(scenes) >= 2
    assert len(study["views"]) == len(scenes) * len(s["angles_deg"])
    assert {b["bits"] for b in study["bit_widths"]} == set(s["bits"])
    levels = {t["levels"] for t in study["delta_d_tables"]}
    assert levels == set(s["delta_d_levels"]) | {"exact"}
    json.dumps(study)                                        # plain data, no inf or NaN
    md = study_markdown(study)
    assert sum(line.startswith("|---") for line in md.splitlines()) == 4
    assert "literal formula" in md


@pytest.mark.slow
def test_study_numbers_behave(study):
    for v in study["views"]:
        # The paper's printed weights sum to 1 - 2xy: the image is darker and worse.
        assert v["literal_brightness_ratio"] < 0.95
        assert v["literal_psnr_db"] < v["continuous_psnr_db"]
        assert 10 < v["discrete_psnr_db"] < 90 and 10 < v["continuous_psnr_db"] < 90
    # Longer words are closer to float64: 16 bits far closer than 8.
    for scene in {b["scene"] for b in study["bit_widths"]}:
        rows = sorted((b for b in study["bit_widths"] if b["scene"] == scene),
                      key=lambda b: b["bits"])
        close = [r["both_psnr_vs_float64_db"] for r in rows]
        assert close == sorted(close) and close[-1] - close[0] > 30
    for t in study["delta_d_tables"]:
        if t["levels"] == 64:
            assert t["psnr_vs_exact_db"] > 60                # 64 tables: nearly exact
    for c in study["reference_convergence"]:
        assert c["psnr_h_vs_half_db"] >= 60
