"""The register-transfer twin (dse/rtl): its image against the emulator bit for bit, its
cycles against the event model run with its unit times, and hand-worked figures."""

from __future__ import annotations

import numpy as np
import pytest

from dse.rtl.model import model_cycles
from dse.rtl.params import MAX_WORD_BITS, round_div
from dse.rtl.sim import simulate_frame, structural_unit_cycles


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
    """Simulate the twin's frame; check its image against the emulator's bit for bit, its
    measured unit times against the design's and its rays against the model's; return
    (frame, model clocks)."""
    cfg, scene, path, emu, p = twin(scene_name, over)
    frame = simulate_frame(p)
    image = emu.render()
    assert frame.rays == image.rays_dispatched > 0
    # Bit for bit: the RTL's words are the emulator's values times 2^b - 1.
    assert np.array_equal(frame.image_words, np.rint(image.rgb * p.scale).astype(np.int64))
    assert np.array_equal(frame.image_words / p.scale, image.rgb)
    design = structural_unit_cycles(p)
    for unit, vals in frame.unit_cycles.items():
        for key, v in vals.items():
            if v is not None:
                assert v == design[unit][key], (unit, key)
    mc, res = model_cycles(cfg, scene, design, str(path), path.parent)
    assert res.rays_dispatched == frame.rays
    return frame, mc


@pytest.mark.parametrize("scene_name, over", [
    ("rtl-parallel", [("volume.n", 4), ("screen.width", 12), ("screen.height", 10)]),
    ("rtl-blobs", [("volume.n", 8), ("screen.width", 16), ("screen.height", 14)]),
    ("rtl-blobs", [("volume.n", 8), ("screen.width", 12), ("screen.height", 12),
                   ("vcp.node_pipeline_stages", 3), ("fifo.vcp_sp", 1), ("fifo.lut_vcp", 2)]),
    ("rtl-parallel", [("volume.n", 8), ("screen.width", 10), ("screen.height", 10),
                      ("lut.delta_d_levels", 2), ("vcp.datapath_bits", 10),
                      ("lut.output_bits", 6), ("fifo.rdp_pvm", 1)]),
])
def test_twin_image_is_the_emulators_and_cycles_are_the_models(twin, scene_name, over):
    frame, mc = _check(twin, scene_name, over)
    assert frame.cycles == mc


def test_twin_cycles_by_hand_on_a_two_by_two_screen_without_culling(twin):
    # Every pixel is dispatched: the RDP takes 9 + 1 clocks a ray (F = 16: 5 division
    # clocks), so the 4th ray enters the FIFO at 40; then PVM 1 + LUT 1 + VCP 2 levels
    # + SP 1 = 45 clocks.
    cfg, scene, path, emu, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 2),
                                                      ("screen.height", 2),
                                                      ("rdp.culling", False)])
    frame = simulate_frame(p)
    assert frame.rays == 4 and frame.cycles == 45
    mc, _ = model_cycles(cfg, scene, structural_unit_cycles(p), str(path), path.parent)
    assert mc == 45


@pytest.mark.parametrize("over", [
    [("volume.n", 8), ("vmu.nodes", 3), ("screen.width", 12), ("screen.height", 12)],
    [("volume.n", 8), ("vmu.nodes", 2), ("vcp.node_pipeline_stages", 2), ("rdp.culling", False),
     ("screen.width", 8), ("screen.height", 8)],
])
def test_folded_nodes_pay_per_pass_in_the_twin_as_in_the_model(twin, over):
    # Folded nodes (docs/machine-model.md, "Folded nodes"): the PVM, the LUT and the VCP
    # take P = ceil(8 / nodes) clocks a ray; the tree has one leaf per node and a pass
    # accumulator.  Image and cycles as the emulator's and the model's.
    frame, mc = _check(twin, "rtl-blobs", over)
    assert frame.cycles == mc


def test_twin_backpressure_from_a_slow_memory_matches_the_model(twin):
    # 16 planes on one node: the PVM needs 16 clocks a ray, more than the RDP's 10, so the
    # one-ray FIFO fills and the RDP waits with its ray (the model's blocking put).
    frame, mc = _check(twin, "rtl-parallel", [("volume.n", 16), ("vmu.nodes", 1),
                                        ("screen.width", 8), ("screen.height", 8),
                                        ("rdp.culling", False), ("fifo.rdp_pvm", 1)])
    # 64 rays, the PVM busy 16 clocks each from the first ray's arrival at 10: 10 + 64 x 16
    # then the LUT's last pass-group (16), the VCP (15 more passes, 1 accumulator) and the
    # SP... computed by the model; here the hand figure is the memory-bound part.
    assert frame.cycles == mc and frame.cycles >= 10 + 64 * 16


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


@pytest.mark.parametrize("scene_name, over", [
    # Continuous, single-ported: 4 reads a plane (the PVM 4 clocks a ray).
    ("rtl-blobs", [("volume.n", 8), ("screen.width", 12), ("screen.height", 12),
                   ("vmu.interpolation", "continuous")]),
    # ... folded (2 nodes: 4 passes x 4 reads = 16 clocks a ray) and memory-bound: the
    # RDP's 10 clocks a ray wait on a one-ray FIFO.
    ("rtl-blobs", [("volume.n", 8), ("vmu.nodes", 2), ("screen.width", 6),
                   ("screen.height", 6), ("rdp.culling", False), ("fifo.rdp_pvm", 1),
                   ("vmu.interpolation", "continuous")]),
    # Split banks: the 4 voxels from 4 parity banks in one clock; folded, 3 nodes.
    ("rtl-blobs", [("volume.n", 8), ("vmu.nodes", 3), ("screen.width", 10),
                   ("screen.height", 10), ("vmu.interpolation", "continuous"),
                   ("vmu.split_banks", True), ("vcp.node_pipeline_stages", 2)]),
    # Culling by spans, discrete and continuous.
    ("rtl-blobs", [("volume.n", 8), ("screen.width", 12), ("screen.height", 12),
                   ("rdp.cull_mode", "spans")]),
    ("rtl-parallel", [("volume.n", 4), ("screen.width", 10), ("screen.height", 8),
                      ("rdp.cull_mode", "spans"), ("fifo.rdp_pvm", 1),
                      ("vmu.interpolation", "continuous"), ("vmu.split_banks", True)]),
])
def test_twin_continuous_model_and_spans_match_emulator_and_model(twin, scene_name, over):
    frame, mc = _check(twin, scene_name, over)
    assert frame.cycles == mc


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
    # 4 x 4 view of rtl-parallel: rows 1 and 2 meet the volume in columns 1 ... 2.
    # Row 0: span set-up, clocks 0-1 (empty).  Row 1: set-up 2-3; pixel (1, 1) 4-12 (9
    # clocks), offered in 13; pixel (2, 1) 14-22, sent 23.  Row 2: 24-25, rays sent in 35
    # and 45.  Row 3: 46-47; the scan ends at 48.  The last ray: PVM 46, LUT 47, VCP
    # 48-49, SP 50, stored at edge 51.
    cfg, scene, path, emu, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 4),
                                                      ("screen.height", 4),
                                                      ("rdp.cull_mode", "spans")])
    assert p.span_table == (None, (1, 2), (1, 2), None)
    frame = simulate_frame(p)
    assert frame.traces["rdp_out"] == [13, 23, 35, 45]
    assert frame.traces["span_start"] == [0, 2, 24, 46]
    assert frame.rays == 4 and frame.cycles == 51
    mc, _ = model_cycles(cfg, scene, structural_unit_cycles(p), str(path), path.parent)
    assert mc == 51


def test_twin_empty_frame_spans_against_pixels_by_hand(twin):
    # 2 x 2 view that misses the volume: spans pay 2 clocks a row (4), pixel tests 9 a
    # pixel (36); the model agrees on both.
    for mode, clocks in (("spans", 4), ("pixels", 36)):
        cfg, scene, path, emu, p = twin("rtl-parallel", [
            ("volume.n", 4), ("screen.width", 2), ("screen.height", 2),
            ("rdp.cull_mode", mode)])
        frame = simulate_frame(p)
        assert frame.rays == 0 and frame.cycles == clocks, mode
        mc, _ = model_cycles(cfg, scene, structural_unit_cycles(p), str(path), path.parent)
        assert mc == clocks, mode
