"""Peer machines modelled in this framework against their published figures."""

from __future__ import annotations

import pytest

from conftest import ROOT, SHARED
from dse.peers import PEERS, compare, table

DOC = ROOT / "docs" / "variants.md"


@pytest.mark.parametrize("fig", PEERS, ids=lambda f: f"{f.peer}-{f.quantity}-{len(f.overrides)}")
def test_modelled_figure_is_within_its_stated_tolerance(fig):
    c = compare(fig, ROOT)
    print(f"{fig.label}: {fig.quantity} modelled {c.modelled:.6g}, published "
          f"{fig.published:.6g}, error {c.rel_error:+.2%} (tolerance {fig.tolerance:.1%})")
    assert c.within_tolerance, (c.modelled, fig.published, c.rel_error)


def test_the_required_peers_are_modelled():
    names = {f.peer for f in PEERS}
    assert {"VolumePro 500", "Cube-4 on Teramac (prototype)"} <= names
    vp = next(f for f in PEERS if f.peer == "VolumePro 500" and f.quantity == "frames_per_s")
    cube = next(f for f in PEERS if f.peer.startswith("Cube-4"))
    assert (vp.published, cube.published) == (30.0, 0.65)


def test_published_figures_are_those_of_the_shared_reference():
    ref = (SHARED / "reference" / "peers.md").read_text()
    for needle in ("0.65 s per frame", "0.96 MHz", "~30 fps", "4 pipelines at 125 MHz",
                   "> 500 M samples/s", "~127 ns", "≈7.45 fps", "25 ms/frame"):
        assert needle in ref, needle


def test_the_docs_state_every_error():
    text = DOC.read_text()
    for fig in PEERS:
        c = compare(fig, ROOT)
        assert f"{c.rel_error:+.2%}" in text, (fig.label, f"{c.rel_error:+.2%}")


def test_the_comparison_table_has_a_row_per_figure():
    rows = table([compare(f, ROOT) for f in PEERS[:2]]).splitlines()
    assert len(rows) == 4 and rows[0].startswith("| peer |")


def test_an_unknown_quantity_is_refused():
    import dataclasses
    fig = dataclasses.replace(PEERS[0], quantity="furlongs")
    with pytest.raises(ValueError, match="unknown quantity 'furlongs'"):
        compare(fig, ROOT)
