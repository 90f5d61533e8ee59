"""Peer machines modelled in this framework against their published figures."""

from __future__ import annotations

import re

import pytest

from dse.report.reproduce.peers import PEERS, ROLES, SOURCES, compare, predictions_table, table

CHECKS = [f for f in PEERS if f.role == "check" and f.tolerance is not None]


@pytest.mark.parametrize("fig", CHECKS, ids=lambda f: f"{f.peer}-{f.quantity}-{len(f.overrides)}")
def test_a_consistency_check_is_within_the_rounding_of_its_figure(fig, root_dir):
    c = compare(fig, root_dir)
    print(f"{fig.label}: {fig.quantity} modelled {c.modelled:.6g}, published "
          f"{fig.published:.6g}, error {c.rel_error:+.2%} (tolerance {fig.tolerance:.1%})")
    assert c.within_tolerance, (c.modelled, fig.published, c.rel_error)


def test_every_figure_has_a_role_a_source_and_its_inputs():
    for f in PEERS:
        assert f.role in ROLES and f.source in SOURCES and f.figure_text and f.inputs, f
        # a prediction is reported, never passed against a tolerance chosen after the fact
        assert (f.role == "prediction") <= (f.tolerance is None), f


def test_every_source_is_a_publication_with_authors_title_and_year():
    for key, cite in SOURCES.items():
        assert re.search(r'"[^"]+"', cite), key                      # a title
        assert re.search(r"\b(19[89]\d|20[0-2]\d|1990s)\b", cite), key   # a year
    for f in PEERS:
        # the figure as the source states it carries the published number
        nums = [float(x) for x in re.findall(r"\d+(?:\.\d+)?", f.figure_text.replace(",", ""))]
        scale = {"frame_time_s": (1, 1e-3), "frames_per_s": (1,), "samples_per_s": (1e6, 1)}
        assert any(abs(n * k - f.published) <= 1e-9 * f.published for n in nums
                   for k in scale[f.quantity]) or f.quantity == "samples_per_s" and \
            "500 million" in f.figure_text, (f.figure_text, f.published)


def test_the_paper_figure_differs_by_the_quarter_megapixel_reading_alone(root_dir):
    # 25 ms reads 1/4 M as 250,000; the model pays 262,144 rays and one pipeline fill.
    fig = next(f for f in PEERS if f.published == 0.025)
    c = compare(fig, root_dir)
    assert fig.tolerance is None and fig.role == "check"
    fill_s = c.modelled - (262_144 - 1) * 100e-9
    assert 0 < fill_s < 2e-6                       # one ray's latency, about 1 us
    assert abs(c.rel_error - (262_144 / 250_000 - 1)) < 1e-4


def test_the_cube4_prediction_is_the_hand_worked_mechanism_and_reported_as_such(root_dir):
    # 128^2 beams x ceil(128 / 4) clocks x (1 / 0.96 MHz), against the published 0.65 s.
    fig = next(f for f in PEERS if f.peer.startswith("Cube-4"))
    c = compare(fig, root_dir)
    assert fig.role == "prediction" and fig.tolerance is None
    # Exactly: (128^2 - 1) beams x 32 clocks, plus one beam's way through the empty
    # pipeline: RDP 1 + PVM 32 + LUT 32 (one look-up per pass of the 4 nodes' 32 passes)
    # + VCP 31 + 3 (the last pass through 2 levels and the pass accumulator) + SP 1 = 100
    # clocks (docs/machine-model.md, "Folded nodes").
    assert c.modelled == pytest.approx(((128 ** 2 - 1) * 32 + 100) * 1041.667e-9, rel=1e-9)
    assert c.rel_error == pytest.approx(0.5461 / 0.65 - 1, abs=1e-3)
    text = predictions_table([c, compare(PEERS[2], root_dir)])
    assert "| VolumePro 500 | no out-of-sample figure |" in text
    assert f"{c.rel_error:+.2%}" in text


def test_the_required_peers_are_modelled():
    names = {f.peer for f in PEERS}
    assert {"VolumePro 500", "Cube-4 on Teramac (prototype)"} <= names
    vp = next(f for f in PEERS if f.peer == "VolumePro 500" and f.quantity == "frames_per_s")
    cube = next(f for f in PEERS if f.peer.startswith("Cube-4"))
    assert (vp.published, cube.published) == (30.0, 0.65)


def test_the_docs_state_every_error_and_every_out_of_sample_verdict(root_dir):
    text = (root_dir / "docs" / "variants.md").read_text()
    for fig in PEERS:
        c = compare(fig, root_dir)
        assert f"{c.rel_error:+.2%}" in text, (fig.label, f"{c.rel_error:+.2%}")
    assert text.count("no out-of-sample figure") >= len({f.peer for f in PEERS}) - 1
    for key in SOURCES:
        assert f"[{key}]" in text, key


def test_the_comparison_table_has_a_row_per_figure(root_dir):
    rows = table([compare(f, root_dir) for f in PEERS[:2]]).splitlines()
    assert len(rows) == 4 and rows[0].startswith("| peer |")
    assert "check: the inputs" in rows[2]


def test_an_unknown_quantity_is_refused(root_dir):
    import dataclasses
    fig = dataclasses.replace(PEERS[0], quantity="furlongs")
    with pytest.raises(ValueError, match="unknown quantity 'furlongs'"):
        compare(fig, root_dir)
