"""Camera conventions, the box test and the RDP's ray set-up."""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from dse.config import load_scene
from dse.geometry import (Camera, count_dispatched, dispatch_mask, meets_box, pixel_rays,
                          principal_axis, setup_rays)


def _meets_exact(o, d, dims) -> bool:
    """Independent box test in exact rational arithmetic (per ray, no numpy)."""
    lo_t, hi_t = None, None
    for a in range(3):
        oa, da, hi = Fraction(o[a]), Fraction(d[a]), Fraction(dims[a] - 1)
        if da == 0:
            if not (0 <= oa <= hi):
                return False
            continue
        t0, t1 = (0 - oa) / da, (hi - oa) / da
        t0, t1 = min(t0, t1), max(t0, t1)
        lo_t = t0 if lo_t is None else max(lo_t, t0)
        hi_t = t1 if hi_t is None else min(hi_t, t1)
    if lo_t is None:
        return True
    return hi_t > 0 and hi_t >= max(lo_t, 0)


def test_vector1_ray_count_matches_the_shared_test_vector(data_dir):
    vec = data_dir / "vectors"
    expected = json.loads((vec / "vector1-expected.json").read_text())
    scene = load_scene(vec / "vector1.yaml")
    cam = Camera.look(scene.camera.eye, scene.camera.look_at, scene.camera.up,
                      scene.camera.fov_deg)
    w, h = expected["screen"]
    n = expected["volume_n"]
    assert count_dispatched(cam, w, h, (n, n, n)) == expected["rays_meeting_volume"]


@pytest.mark.parametrize("scene_file", ["close-oblique.yaml", "standard.yaml"])
def test_dispatch_mask_matches_an_exact_independent_count(scenes_dir, scene_file):
    scene = load_scene(scenes_dir / scene_file)
    c = scene.camera
    cam = Camera.look(c.eye, c.look_at, c.up, c.fov_deg)
    w, h = 48, 36
    dims = scene.volume.dims
    origins, dirs = pixel_rays(cam, w, h)
    exact = np.array([[_meets_exact(origins[q, k], dirs[q, k], dims) for k in range(w)]
                      for q in range(h)])
    mask = dispatch_mask(cam, w, h, dims)
    assert 0 < exact.sum() < w * h           # the scene really culls some rays
    assert np.array_equal(mask, exact)


def test_pixel_convention_centre_rays_and_row_order():
    cam = Camera.look([0, -10, 0], [0, 0, 0], [0, 0, 1], 90.0)
    o, d = pixel_rays(cam, 4, 2)
    # row 0 is at the top: positive u (z) component
    assert d[0, 0, 2] > 0 and d[1, 0, 2] < 0
    # column 0 is on the left: r = f x up = (0,1,0) x (0,0,1) = (1,0,0) -> negative x
    assert d[0, 0, 0] < 0 and d[0, 3, 0] > 0
    # sx = (2(c+0.5)/W - 1) W/H, sy = 1 - 2(q+0.5)/H, tan(45) = 1
    sx, sy = (2 * 0.5 / 4 - 1) * 2, 1 - 2 * 0.5 / 2
    expect = np.array([sx, 1.0, sy]) / np.linalg.norm([sx, 1.0, sy])
    assert np.allclose(d[0, 0], expect, atol=1e-15)
    assert np.allclose(o, [0, -10, 0])


def test_parallel_projection_origins_and_direction():
    cam = Camera.look([0, -10, 0], [0, 0, 0], [0, 0, 1], 30.0, "parallel", parallel_scale=2.0)
    o, d = pixel_rays(cam, 2, 2)
    assert np.allclose(d, [0, 1, 0])
    assert np.allclose(o[0, 0], [-1.0, -10, 1.0])     # sx = -0.5, sy = 0.5, scale 2


def test_box_is_closed_grazing_rays_meet_it():
    dims = (4, 4, 4)                                   # box [0, 3]^3
    o = np.array([[-1.0, 0.0, 0.0], [-1.0, 3.0, 3.0], [-1.0, 3.0000001, 0.0],
                  [-1.0, -1.0, 1.0], [1.0, 1.0, 1.0], [5.0, 1.0, 1.0]])
    d = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0],
                  [1.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    # along an edge, along the opposite edge, just outside, through a single
    # edge point (corner of the xy projection), from inside, pointing away
    assert meets_box(o, d, dims).tolist() == [True, True, False, True, True, False]


def test_ray_starting_on_a_face_and_leaving_does_not_meet():
    o = np.array([[0.0, 1.0, 1.0], [0.0, 1.0, 1.0]])
    d = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert meets_box(o, d, (4, 4, 4)).tolist() == [False, True]


def test_principal_axis_ties_go_to_the_lower_axis():
    d = np.array([[1, 1, 1], [0.5, -1, 1], [0, 1, -1], [-2, 1, 1], [0.1, 0.2, -0.3]])
    assert principal_axis(d).tolist() == [0, 1, 1, 0, 2]


@settings(max_examples=60, deadline=None)
@given(ex=st.floats(-50, 80), ey=st.floats(-50, 80), ez=st.floats(-50, 80),
       lx=st.floats(0, 15), ly=st.floats(0, 15), lz=st.floats(0, 15))
def test_ray_setup_samples_lie_on_the_ray(ex, ey, ez, lx, ly, lz):
    eye = np.array([ex, ey, ez])
    look = np.array([lx, ly, lz])
    f = look - eye
    if np.linalg.norm(f) < 1e-3 or np.linalg.norm(np.cross(f, [0, 0, 1])) < 1e-3 * np.linalg.norm(f):
        return
    cam = Camera.look(eye, look, [0, 0, 1], 40.0)
    rs = setup_rays(cam, 9, 7, (16, 16, 16), culling=True)
    for j in range(len(rs)):
        a = int(rs.axis[j])
        b, c = [k for k in range(3) if k != a]
        o, d = rs.origin[j], rs.direction[j]
        for i in (0, 7, 15):
            t = (i - o[a]) / d[a]
            p = o + t * d
            assert p[a] == pytest.approx(i, abs=1e-9)
            assert rs.entry[j, 0] + i * rs.step[j, 0] == pytest.approx(p[b], abs=1e-7)
            assert rs.entry[j, 1] + i * rs.step[j, 1] == pytest.approx(p[c], abs=1e-7)
        assert 1.0 <= rs.delta_d[j] <= np.sqrt(3) + 1e-12
        assert rs.delta_d[j] == pytest.approx(1.0 / abs(d[a]))
        assert rs.sign[j] == (1 if d[a] > 0 else -1)


def test_setup_rays_dispatch_order_is_scan_order_and_matches_mask(scenes_dir):
    scene = load_scene(scenes_dir / "close-oblique.yaml")
    c = scene.camera
    cam = Camera.look(c.eye, c.look_at, c.up, c.fov_deg)
    rs = setup_rays(cam, 40, 30, scene.volume.dims)
    mask = dispatch_mask(cam, 40, 30, scene.volume.dims)
    assert np.array_equal(rs.pixel, np.flatnonzero(mask.reshape(-1)))
    everything = setup_rays(cam, 40, 30, scene.volume.dims, culling=False)
    assert len(everything) == 40 * 30


def test_counting_in_chunks_equals_one_pass(scenes_dir):
    scene = load_scene(scenes_dir / "standard.yaml")
    c = scene.camera
    cam = Camera.look(c.eye, c.look_at, c.up, c.fov_deg)
    one = int(dispatch_mask(cam, 200, 150, (512,) * 3).sum())
    assert count_dispatched(cam, 200, 150, (512,) * 3, chunk_pixels=1000) == one


def test_no_pixel_outside_the_screen_rect_is_dispatched():
    # The fused renderer culls pixels outside screen_rect without their box test: the
    # rectangle must hold every pixel whose ray meets the box, for any camera.
    from dse.geometry.raysetup import screen_rect
    rng = np.random.default_rng(11)
    skipped = []
    for _ in range(600):
        dims = tuple(int(x) for x in rng.integers(2, 40, 3))
        centre = np.array(dims) / 2
        parallel = bool(rng.random() < 0.3)
        eye = centre + rng.uniform(0.1, 4.0) * max(dims) * rng.normal(size=3)
        look = centre + rng.normal(size=3) * max(dims) * 0.5
        up = rng.normal(size=3)
        f = look - eye
        if np.linalg.norm(np.cross(f, up)) < 1e-6 * np.linalg.norm(f) * np.linalg.norm(up):
            continue
        cam = Camera.look(eye, look, tuple(up), float(rng.uniform(5, 120)),
                          "parallel" if parallel else "perspective",
                          float(rng.uniform(1, 50)) if parallel else None)
        w, h = int(rng.integers(1, 60)), int(rng.integers(1, 60))
        mask = dispatch_mask(cam, w, h, dims, True)
        c_lo, c_hi, q_lo, q_hi = screen_rect(cam, w, h, dims)
        inside = np.zeros_like(mask)
        inside[max(q_lo, 0):q_hi + 1, max(c_lo, 0):c_hi + 1] = True
        assert not np.any(mask & ~inside)
        skipped.append(1.0 - inside.mean())
    assert np.mean(skipped) > 0.3             # and it does leave many pixels out


def test_banded_ray_setup_equals_the_whole_screen():
    cam = Camera.look([40, -30, 20], [7, 7, 7])
    whole = setup_rays(cam, 20, 12, (8, 8, 8), True)
    parts = [setup_rays(cam, 20, 12, (8, 8, 8), True, slice(q, q + 5)) for q in (0, 5, 10)]
    assert np.array_equal(np.concatenate([p.pixel for p in parts]), whole.pixel)
    assert np.array_equal(np.concatenate([p.entry for p in parts]), whole.entry)
