"""The RDP's culling modes (rdp.cull_mode) and the memory's access time (memory.access_ns),
against timelines worked out by hand (docs/machine-model.md).

The scene: a 3 x 3 x 4 volume (the box [0, 2] x [0, 2] x [0, 3]) seen along +z in
parallel projection on 5 x 5 pixels, one world unit apart: pixel column c looks down
x = 3 - c, row q down y = 3 - q, so the rays of rows 1 ... 3 and columns 1 ... 3 meet
the box (x or y = 0 or 2 graze a face, which counts) and 9 of the 25 are dispatched.
Unit times: ray set-up 50, PVM 100, LUT 35, VCP 2 levels x 80 (a ray every 80), SP 50
(ns): after the PVM a ray takes 35 + 160 + 50 = 245 ns.
"""

from __future__ import annotations

import pytest

from dse.api import ray_stream, resolve_geometry, simulate
from dse.config import SceneConfig


NS = 1000
BASE = dict(volume__n=4, screen__width=5, screen__height=5)
SCENE = SceneConfig.model_validate({
    "camera": {"eye": [1, 1, -10], "look_at": [1, 1, 0], "up": [0, 1, 0],
               "projection": "parallel", "parallel_scale": 2.5},
    "volume": {"dims": [3, 3, 4]}}, strict=False)

CASES = {
    # Spans, 100 ns a row.  Row 0: empty span [0, 100].  Row 1: span [100, 200], rays sent
    # at 250, 300, 350; row 2: span [350, 450], rays at 500, 550, 600; row 3: span
    # [600, 700], rays at 750, 800, 850; row 4: span [850, 950].  The PVM reads from 250
    # back to back (each ray is there before the last read ends): 250 + 9 x 100 = 1150,
    # + 245 = 1395 ns.  RDP busy 5 x 100 + 9 x 50 = 950, more than the PVM's 900: the
    # busiest unit (the model's bottleneck) is the RDP, though its set-ups are hidden.
    "spans": ({}, 1395, 950, "rdp"),
    # Pixels, 50 ns a test.  Row 0: 5 tests [0, 250]; row 1: test c0, then rays at 400,
    # 500, 600, test c4 [600, 650]; row 2: c0, rays at 800, 900, 1000, c4; row 3: rays at
    # 1200, 1300, 1400; row 4 tested [1450, 1700].  PVM: [400, 700], [800, 1100],
    # [1200, 1500]; the last ray is stored at 1500 + 245 = 1745 ns.  RDP busy 25 x 50 +
    # 9 x 50 = 1700: the RDP is the bottleneck.
    "pixels-50": ({"rdp__cull_mode": "pixels", "rdp__pixel_test_ns": 50}, 1745, 1700, "rdp"),
    # Free tests (the model before cull_mode): rays ready at 50, 100, ...; PVM from 50:
    # 50 + 900 + 245 = 1195 ns; free span set-ups give the same.
    "pixels-0": ({"rdp__cull_mode": "pixels", "rdp__pixel_test_ns": 0}, 1195, 450, "pvm"),
    "spans-0": ({"rdp__span_setup_ns": 0}, 1195, 450, "pvm"),
    # No culling: 25 rays, nothing tested or set up per row: 50 + 2500 + 245 = 2795 ns.
    "no-culling": ({"rdp__culling": False}, 2795, 1250, "pvm"),
}


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("fidelity", ["event", "vector"])
def test_culling_timelines_worked_by_hand(name, fidelity, make_machine):
    over, frame_ns, rdp_busy_ns, bottleneck = CASES[name]
    r = simulate(make_machine(**BASE, **over), SCENE, fidelity=fidelity)
    assert r.rays_dispatched == (25 if name == "no-culling" else 9)
    assert r.frame_time_ps == frame_ns * NS
    assert r.units["rdp"].busy_ps == rdp_busy_ns * NS
    assert r.bottleneck == bottleneck


def test_the_closed_form_is_a_lower_bound_with_span_set_ups_and_exact_without(make_machine):
    spans = simulate(make_machine(**BASE), SCENE, fidelity="analytic")
    assert spans.why.startswith("approximate") and "span set-ups" in spans.why
    assert spans.frame_time_ps <= 1395 * NS
    free = simulate(make_machine(**BASE, rdp__span_setup_ns=0), SCENE, fidelity="analytic")
    assert free.why.startswith("exact") and free.frame_time_ps == 1195 * NS


def test_tiles_set_up_a_span_per_row_of_each_tile(make_machine):
    # Tiles of 2: ceil(5 / 2) = 3 tile columns, so 5 rows x 3 = 15 segments of 100 ns,
    # plus 9 rays x 50: RDP busy 1950 ns.  The rays are the same 9.
    cfg = make_machine(**BASE, rdp__order="tiles", rdp__tile_px=2)
    s = ray_stream(cfg, resolve_geometry(cfg, SCENE))
    assert s.span_starts.size == 15 and s.dispatched == 9
    for fidelity in ("event", "vector"):
        r = simulate(cfg, SCENE, fidelity=fidelity)
        assert r.units["rdp"].busy_ps == 1950 * NS


def test_rows_of_a_box_are_always_one_span_on_the_shipped_scenes(make_machine, scenes_dir):
    from dse.config import load_scene
    from dse.geometry.raysetup import screen_mask
    from dse.machine.scanorder import row_holes

    cfg = make_machine(screen__width=256, screen__height=256)
    for path in sorted(scenes_dir.glob("*.yaml")):
        geom = resolve_geometry(cfg, load_scene(path), base_dir=scenes_dir)
        mask = screen_mask(geom.camera, 256, 256, geom.dims, True)
        assert row_holes(mask) == 0, path.name
    import numpy as np
    assert row_holes(np.array([[0, 1, 0, 1]], bool)) == 1


# Memory access apart from the cycle: n = 1, RDP 10 ns a ray, PVM 100 ns a read, LUT,
# VCP and SP free, 4 rays, pixel order with free tests.
TINY = dict(volume__n=1, screen__width=4, screen__height=1, rdp__ray_setup_ns=10,
            rdp__cull_mode="pixels", rdp__pixel_test_ns=0, lut__latency_ns=0,
            sp__pixel_ns=0, rdp__culling=False)


@pytest.mark.parametrize("access_ns, frame_ns, latency_ns", [
    # access = cycle: reads [10, 110], [110, 210], [210, 310], [310, 410]: 410 ns.
    (None, 410, 110),
    # access 260: data out 160 ns after each read; the PVM holds ceil(260 / 100) = 3 rays,
    # so ray 3 is taken at 310 (ray 0 left at 270): out at 410 + 160 = 570 ns.
    (260, 570, 270),
    # access 60: data out 40 ns before the cycle ends; the last out at 410 - 40 = 370 ns.
    (60, 370, 70),
])
@pytest.mark.parametrize("fidelity", ["event", "vector", "analytic"])
def test_memory_access_time_moves_the_latency_and_only_that(access_ns, frame_ns, latency_ns,
                                                            fidelity, make_machine):
    over = dict(TINY) if access_ns is None else dict(TINY, memory__access_ns=access_ns)
    r = simulate(make_machine(**over), fidelity=fidelity)
    assert r.frame_time_ps == frame_ns * NS
    assert r.latency_ps == latency_ns * NS


def test_an_access_beyond_what_the_fifo_covers_costs_frame_time(make_machine):
    # With the SP at 100 ns a ray and every FIFO one ray deep the SP bounds the frame
    # either way; the data on its way waits in the PVM, which holds 3 rays: frame = first
    # ray out + 3 x 100 + 100.  access = cycle: ray 0 out at 110, SP [110, 210], ...,
    # [410, 510]: 510 ns.  access 260: ray 0 out at 270, SP [270, 370] ... [570, 670].
    base = dict(TINY, sp__pixel_ns=100, fifo__pvm_lut=1, fifo__lut_vcp=1, fifo__vcp_sp=1)
    for access, frame in ((None, 510), (260, 670)):
        over = base if access is None else dict(base, memory__access_ns=access)
        for fidelity in ("event", "vector"):
            assert simulate(make_machine(**over), fidelity=fidelity).frame_time_ps == frame * NS
