"""The reproduction's culling table and assumptions tornado (dse.report.reproduce.assumptions)."""

from __future__ import annotations

import pytest

from dse.config import load_machine
from dse.report.document import Document, to_markdown
from dse.report.reproduce.assumptions import assumptions_section, compute_assumptions
from dse.report.reproduce.run import _variant_maker


@pytest.fixture(scope="module")
def small():
    base = load_machine(None, [("screen.width", 96), ("screen.height", 96)])
    return compute_assumptions(_variant_maker(base)[1])


def test_culling_table_against_hand_formulas(small):
    d, P = small["rays_dispatched"], small["pixels"]
    assert P == 96 * 96 and 0 < d < P
    rows = {(r["mode"], r["unit_ns"]): r for r in small["culling"]}
    # Free tests: memory-bound, (d - 1) x 100 ns + the 955 ns latency of one ray.
    assert rows[("pixels", 0)]["frame_time_s"] == pytest.approx(((d - 1) * 100 + 955) * 1e-9)
    # 50 ns tests: the RDP works P x 50 + d x 50 ns, more than the PVM's d x 100.
    r50 = rows[("pixels", 50)]
    assert r50["rdp_busy_s"] == pytest.approx((P * 50 + d * 50) * 1e-9)
    assert r50["bottleneck"] == "rdp" and r50["frame_time_s"] >= r50["rdp_busy_s"]
    # Full screen: (P - 1) x 100 + 955 ns; every speed-up is full / frame.
    full = small["full_screen"]["frame_time_s"]
    assert full == pytest.approx(((P - 1) * 100 + 955) * 1e-9)
    for r in small["culling"]:
        assert r["speed_up"] == pytest.approx(full / r["frame_time_s"])
    # Slower tests never speed the frame up.
    frames = [rows[("pixels", t)]["frame_time_s"] for t in (0, 10, 25, 50)]
    assert frames == sorted(frames)
    # The RDP's work meets the PVM's at d (100 - 50) / P ns a pixel.
    assert small["rdp_crossing"]["pixel_test_ns"] == pytest.approx(d * 50 / P)
    # Spans at 100 ns a row: RDP busy 96 x 100 + d x 50 ns.
    sp = rows[("spans", 100.0)]
    assert sp["rdp_busy_s"] == pytest.approx((96 * 100 + d * 50) * 1e-9)


def test_tornado_is_largest_first_and_doubling_the_vcp_node_moves_the_bottleneck(small):
    t = small["tornado"]
    keys = [e["key"] for e in t]
    assert set(keys) >= {"rdp.ray_setup_ns", "rdp.span_setup_ns", "lut.latency_ns",
                         "vcp.node_latency_ns", "sp.pixel_ns", "fifo.rdp_pvm"}
    size = [max(abs(v["delta_s"]) for v in e["views"]["standard"].values()) for e in t]
    assert size == sorted(size, reverse=True)
    vcp = t[0]
    assert vcp["key"] == "vcp.node_latency_ns"
    # 160 ns nodes: the VCP takes a ray every 160 ns, not the memory's 100.
    assert vcp["views"]["full_screen"]["x2"]["bottleneck"] == "vcp"
    P = small["pixels"]
    assert vcp["views"]["full_screen"]["x2"]["frame_time_s"] == pytest.approx(
        ((P - 1) * 160 + 50 + 100 + 35 + 9 * 160 + 50) * 1e-9)
    # Under the default spans the pixel test changes nothing.
    test = next(e for e in t if e["key"] == "rdp.pixel_test_ns")
    assert all(v["delta_s"] == 0 for v in test["views"]["standard"].values())


def test_the_sections_are_written(small):
    doc = Document("t")
    assumptions_section(doc, {"assumptions": small}, "svg")
    md = to_markdown(doc)
    assert "## What culling costs the RDP" in md and "## What each assumption moves" in md
    assert "`vcp.node_latency_ns`" in md
    empty = Document("t")
    assumptions_section(empty, {}, "svg")
    assert "culling costs" not in to_markdown(empty)
