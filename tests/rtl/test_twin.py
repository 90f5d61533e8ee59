"""The register-transfer twin (dse/rtl): its image against the emulator bit for bit, its
cycles and counters against the event model of the same config (nothing read back from
the simulation), and frames worked by hand."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from dse.rtl.model import compare_counters, model_frame
from dse.rtl.params import MAX_WORD_BITS, round_div
from dse.rtl.sim import simulate_frame


def test_round_div_is_exact_rounding_for_every_product_of_two_words():
    # Exhaustive up to 12 bits (docs/rtl.md proves every width; python -m dse.bench.rtl
    # --rounding checks all up to MAX_WORD_BITS).
    for b in range(1, min(MAX_WORD_BITS, 12) + 1):
        s = (1 << b) - 1
        x = np.arange(s * s + 1, dtype=np.int64)
        t = x + (1 << (b - 1))
        assert np.array_equal((t + (t >> b)) >> b, (2 * x + s) // (2 * s)), b
    assert round_div(127 * 255, 8) == 127 and round_div(128, 8) == 1 and round_div(127, 8) == 0


def _check(twin, scene_name, over):
    """Simulate the twin's frame; check its image against the emulator's bit for bit, and
    its cycles, unit counters and FIFO maxima against the event model's of the same
    config; return (frame, model frame)."""
    cfg, scene, path, emu, p = twin(scene_name, over)
    frame = simulate_frame(p)
    image = emu.render()
    assert frame.rays == image.rays_dispatched
    # Bit for bit: the RTL's words are the emulator's values times 2^b - 1.
    assert np.array_equal(frame.image_words, np.rint(image.rgb * p.scale).astype(np.int64))
    # The hardware's frame counter is the clocks the testbench ran after the start-up.
    assert frame.cycles == frame.sim_cycles - frame.fill_clocks
    mf = model_frame(cfg, scene, str(path), path.parent)
    assert mf.result.rays_dispatched == frame.rays
    assert frame.cycles == mf.cycles
    assert compare_counters(frame.units, mf.units) == []
    assert compare_counters(frame.fifos, mf.fifos) == []
    return frame, mf


SMALL = [("volume.n", 8), ("screen.width", 10), ("screen.height", 10)]


def test_twin_with_a_slow_rdp_a_pipelined_lut_and_other_words(twin):
    # A 3-clock pixel test, a 2-clock ray set-up, a 2-clock LUT in 2 stages (1 clock a
    # pass), two Delta-d tables, 10-bit VCP words from 6-bit LUT words (the regimes,
    # tests/rtl/test_regimes.py, cover the other bottlenecks).
    frame, mf = _check(twin, "rtl-parallel", [
        ("volume.n", 8), ("screen.width", 8), ("screen.height", 8),
        ("rdp.pixel_test_ns", 150), ("rdp.ray_setup_ns", 100), ("lut.latency_ns", 100),
        ("lut.pipeline_stages", 2), ("lut.delta_d_levels", 2), ("vcp.datapath_bits", 10),
        ("lut.output_bits", 6)])
    assert mf.bottleneck == "rdp"
    # 64 pixels tested at 3 clocks and every ray set up in 2: the RDP's busy clocks.
    assert frame.units["rdp"]["busy"] == 64 * 3 + 2 * frame.rays


@pytest.mark.parametrize("over", [
    # Folded nodes, culling off, 2-stage VCP nodes: the tail (passes, accumulator) shows.
    SMALL[:1] + [("vmu.nodes", 2), ("vcp.node_pipeline_stages", 2), ("vcp.node_latency_ns", 100),
                 ("rdp.culling", False), ("screen.width", 6), ("screen.height", 6)],
    # Continuous, single-ported banks (4 reads of 2 clocks a plane), spans.
    SMALL + [("vmu.interpolation", "continuous"), ("rdp.cull_mode", "spans")],
    # Continuous on split banks, 3 folded nodes.
    SMALL + [("vmu.interpolation", "continuous"), ("vmu.split_banks", True), ("vmu.nodes", 3)],
])
def test_twin_folded_continuous_and_spans_match_emulator_and_model(twin, over):
    _check(twin, "rtl-blobs", over)


def test_twin_by_hand_on_a_two_by_two_screen_without_culling(twin):
    # Without culling the RDP sets up a ray a clock (rdp.ray_setup_ns = 1 clock): rays
    # enter the FIFO at 1, 2, 3, 4.  The PVM (2 clocks a read) takes them at 1, 3, 5, 7
    # and hands them on at 3, 5, 7, 9; the last: LUT 9-10, VCP (2 levels) 10-12, SP 12-13.
    # Frame 13 clocks; PVM busy 8, starved 13 - 8 = 5; the FIFO to the PVM holds 2 (at 4).
    cfg, scene, path, emu, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 2),
                                                      ("screen.height", 2),
                                                      ("rdp.culling", False)])
    frame = simulate_frame(p)
    assert frame.rays == 4 and frame.cycles == 13
    assert frame.traces["rdp_out"] == [0, 1, 2, 3]          # handshake clocks: k + 1
    assert frame.traces["store"] == [6, 8, 10, 12]
    u = frame.units
    assert (u["pvm"]["busy"], u["pvm"]["starved"], u["pvm"]["blocked"]) == (8, 5, 0)
    assert (u["rdp"]["busy"], u["rdp"]["blocked"]) == (4, 0)
    assert frame.fifos["rdp->pvm"]["max_occupancy"] == 2
    mf = model_frame(cfg, scene, str(path), path.parent)
    assert mf.cycles == 13 and mf.units["pvm"]["busy"] == 8


def test_twin_empty_frame_spans_against_pixels_by_hand(twin):
    # A 2 x 2 view that misses the volume: spans pay 2 clocks a row (4), a 3-clock pixel
    # test 3 a pixel (12); the model agrees on both.
    for mode, clocks in (("spans", 4), ("pixels", 12)):
        cfg, scene, path, emu, p = twin("rtl-parallel", [
            ("volume.n", 4), ("screen.width", 2), ("screen.height", 2),
            ("rdp.cull_mode", mode), ("rdp.pixel_test_ns", 150)])
        frame = simulate_frame(p)
        assert frame.rays == 0 and frame.cycles == clocks, mode
        assert model_frame(cfg, scene, str(path), path.parent).cycles == clocks, mode


def test_a_broken_twin_differs_from_the_model(twin):
    # One idle clock before each ray sent (a test-only parameter of the RDP): the frame,
    # the RDP's busy clocks and the comparison all show it.
    cfg, scene, path, emu, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 2),
                                                      ("screen.height", 2),
                                                      ("rdp.culling", False)])
    bad = dataclasses.replace(p, clocks=dataclasses.replace(p.clocks, rdp_extra=1))
    frame = simulate_frame(bad)
    mf = model_frame(cfg, scene, str(path), path.parent)
    assert frame.cycles != mf.cycles
    assert any(d.startswith("rdp.busy") for d in compare_counters(frame.units, mf.units))


def _float_lerps(v0, v1, v2, v3, x, w):
    """The emulator's continuous value (dse/render/compiled.py ``_bilinear``), float64."""
    p = v0 + x * (v1 - v0)
    q = v2 + x * (v3 - v2)
    return np.floor(p + w * (q - p) + 0.5)


def test_ralu_integer_bilinear_equals_the_emulators_float_lerps():
    # The twin's RALU (dse/rtl/pvm.py): lo = v0 2^F + X (v1 - v0), hi likewise,
    # val = lo 2^F + W (hi - lo), value = (val + 2^(2F-1)) >> 2F.  On weights that are
    # multiples of 2^-F the emulator's float64 lerps are exact, so the two must agree on
    # every input; checked on 200,000 random ones and the corners, F = 16 and F = 4.
    rng = np.random.default_rng(7)
    for F in (16, 4):
        N = 200_000
        v = rng.integers(0, 256, size=(4, N))
        v[:, :4] = [[0, 255, 255, 0], [255, 0, 0, 255], [0, 255, 0, 255], [255, 0, 255, 0]]
        X = rng.integers(0, 1 << F, size=N)
        W = rng.integers(0, 1 << F, size=N)
        X[:2], W[:2] = (1 << (F - 1)), (1 << F) - 1
        lo = (v[0] << F) + X * (v[1] - v[0])
        hi = (v[2] << F) + X * (v[3] - v[2])
        val = (lo << F) + W * (hi - lo)
        rtl = (val + (1 << (2 * F - 1))) >> (2 * F)
        emu = _float_lerps(*(x.astype(np.float64) for x in v), X / 2.0 ** F, W / 2.0 ** F)
        assert np.array_equal(rtl, emu.astype(np.int64)), F
        assert rtl.min() >= 0 and rtl.max() <= 255
    # By hand: the middle of 0, 255 / 0, 255 rows (x = 1/2, w = 0) is 127.5, rounded up.
    F = 16
    lo = (0 << F) + (1 << (F - 1)) * 255
    assert ((lo << F) + (1 << (2 * F - 1))) >> (2 * F) == 128


def test_split_banks_by_hand():
    from dse.rtl.params import split_banks
    # One node, one pass, axis 0's plane of 3 x 3 voxels numbered 0 ... 8 (b major):
    # parity (0, 0) holds b, c in {0, 2}: 0, 2, 6, 8; (0, 1): c = 1 -> 1, -, 7, -;
    # (1, 0): b = 1 -> 3, 5, -, -; (1, 1): 4 (the rest 0).  hb = hc = 2.
    plane = list(range(9))
    out = split_banks(((plane, plane, plane),), ((3, 3), (3, 3), (3, 3)), 1)
    assert out[0][0] == ([0, 2, 6, 8], [1, 0, 7, 0], [3, 5, 0, 0], [4, 0, 0, 0])


def test_twin_continuous_image_is_not_the_discrete_one(twin):
    # The interpolation is really exercised: the same view's discrete image differs.
    base = [("volume.n", 8), ("screen.width", 12), ("screen.height", 12)]
    _, _, _, emu_d, _ = twin("rtl-blobs", base)
    _, _, _, emu_c, p = twin("rtl-blobs", base + [("vmu.interpolation", "continuous")])
    frame = simulate_frame(p)
    cont = np.rint(emu_c.render().rgb * p.scale).astype(np.int64)
    disc = np.rint(emu_d.render().rgb * p.scale).astype(np.int64)
    assert np.array_equal(frame.image_words, cont)
    assert (cont != disc).sum() > 20


def test_twin_spans_by_hand(twin):
    # 4 x 4 view of rtl-parallel: rows 1 and 2 meet the volume in columns 1 ... 2.  Row
    # set-ups 2 clocks, rays 1 clock: row 0 0-1; row 1 2-3, rays sent in clocks 4 and 5
    # (model times 5, 6); row 2 6-7, rays in 8 and 9; row 3 10-11: the scan ends at 12.
    # The PVM (2 clocks) takes the rays at 5, 7, 9, 11 and hands the last on at 13: LUT
    # 13-14, VCP 14-16, SP 16-17.  Frame 17 clocks.
    cfg, scene, path, emu, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 4),
                                                      ("screen.height", 4),
                                                      ("rdp.cull_mode", "spans")])
    assert p.span_table == (None, (1, 2), (1, 2), None)
    frame = simulate_frame(p)
    assert frame.traces["rdp_out"] == [4, 5, 8, 9]
    assert frame.rays == 4 and frame.cycles == 17
    assert frame.units["rdp"]["busy"] == 12 and frame.units["pvm"]["busy"] == 8
    assert model_frame(cfg, scene, str(path), path.parent).cycles == 17
