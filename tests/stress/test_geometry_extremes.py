"""Numerical stress of the geometry: odd cameras, grazing rays, eyes inside or far away.

Checks: no NaN or Inf in any dispatched ray's set-up, Delta-d in [1, sqrt 3], samples on
their planes, deterministic principal axes on exact diagonals, and the box test's exact
behaviour at faces, edges and corners.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from dse.geometry import (Camera, count_dispatched, dispatch_mask, meets_box, principal_axis,
                          screen_mask, setup_rays)


def _check_setup(rs, n):
    for name in ("origin", "direction", "entry", "step", "delta_d"):
        arr = getattr(rs, name)
        assert np.all(np.isfinite(arr)), name
    assert np.all(rs.delta_d >= 1.0) and np.all(rs.delta_d <= math.sqrt(3) * (1 + 1e-15))
    # the principal axis is the largest |component|: |step| <= 1
    assert np.all(np.abs(rs.step) <= 1.0 + 1e-15)


CAMERAS = {
    "axis-aligned": dict(eye=[7.5, -40, 7.5], look_at=[7.5, 7.5, 7.5]),
    "exact-diagonal": dict(eye=[-30, -30, -30], look_at=[7.5, 7.5, 7.5], up=[0, 0, 1]),
    "eye-inside": dict(eye=[5, 6, 7], look_at=[10, 10, 10]),
    "eye-on-a-face": dict(eye=[0, 7, 7], look_at=[10, 7, 9]),
    "eye-on-a-corner": dict(eye=[0, 0, 0], look_at=[10, 10, 12]),
    "far-away-1e9": dict(eye=[1e9, -7e8, 4e8], look_at=[7.5, 7.5, 7.5], fov_deg=1e-6),
    "fov-near-0": dict(eye=[60, -50, 40], look_at=[7.5, 7.5, 7.5], fov_deg=1e-9),
    "fov-near-180": dict(eye=[60, -50, 40], look_at=[7.5, 7.5, 7.5], fov_deg=179.999999),
    "parallel": dict(eye=[60, -50, 40], look_at=[7.5, 7.5, 7.5], projection="parallel",
                     parallel_scale=12.0),
    "parallel-axis": dict(eye=[7.5, -50, 7.5], look_at=[7.5, 7.5, 7.5], projection="parallel",
                          parallel_scale=7.5),
}


@pytest.mark.parametrize("name", sorted(CAMERAS))
@pytest.mark.parametrize("dims", [(16, 16, 16), (16, 16, 1), (1, 1, 1), (16, 1, 9)])
def test_ray_setup_is_finite_and_in_range(name, dims):
    cam = Camera.look(**{"up": [0, 0, 1], "fov_deg": 40, **CAMERAS[name]})
    rs = setup_rays(cam, 33, 17, dims)
    _check_setup(rs, 16)
    everything = setup_rays(cam, 33, 17, dims, culling=False)
    _check_setup(everything, 16)
    assert np.array_equal(screen_mask(cam, 33, 17, dims, chunk_pixels=40),
                          dispatch_mask(cam, 33, 17, dims))


def test_eye_inside_the_volume_sees_it_with_every_ray():
    cam = Camera.look([5, 6, 7], [10, 10, 10], [0, 0, 1], 120.0)
    assert count_dispatched(cam, 40, 30, (16, 16, 16)) == 1200


def test_eye_on_a_face_sees_only_the_inward_half():
    cam = Camera.look([0, 7.5, 7.5], [-10, 7.5, 7.5], [0, 0, 1], 60.0)   # looking outwards
    assert count_dispatched(cam, 20, 20, (16, 16, 16)) == 0
    cam = Camera.look([0, 7.5, 7.5], [10, 7.5, 7.5], [0, 0, 1], 60.0)    # looking inwards
    assert count_dispatched(cam, 20, 20, (16, 16, 16)) == 400


def test_far_eye_with_a_tiny_field_of_view_still_hits_the_box():
    # at 1e9 voxels a 16-voxel box subtends ~1.8e-8 rad: give it ~1e-6 deg of view
    cam = Camera.look([1e9, 0, 0], [7.5, 7.5, 7.5], [0, 0, 1], 1e-6)
    hits = count_dispatched(cam, 64, 64, (16, 16, 16))
    assert 0 < hits < 64 * 64


@pytest.mark.parametrize("d, axis", [
    ((1, 1, 1), 0), ((-1, 1, 1), 0), ((0, -1, 1), 1), ((1, 0, -1), 0),
    ((0.3, -0.3, 0.1), 0), ((0.1, 0.3, -0.3), 1)])
def test_diagonal_ties_choose_the_lowest_axis(d, axis):
    assert principal_axis(np.array([d], dtype=float))[0] == axis


def test_ray_through_the_box_at_a_single_point():
    # passes through the corner (0, 0, 0) only
    o = np.array([[-1.0, 1.0, 0.0], [-1.0, 1.0, -1e-12]])
    d = np.array([[1.0, -1.0, 0.0], [1.0, -1.0, 0.0]])
    assert meets_box(o, d, (4, 4, 4)).tolist() == [True, False]


@settings(max_examples=200, deadline=None)
@given(o=st.tuples(*[st.floats(-1e6, 1e6)] * 3),
       d=st.tuples(*[st.floats(-1, 1)] * 3),
       dims=st.tuples(*[st.integers(1, 2048)] * 3))
def test_box_test_never_produces_nan_and_agrees_with_sampling(o, d, dims):
    o = np.array([o], dtype=float)
    d = np.array([d], dtype=float)
    if not np.any(d):
        return
    hit = bool(meets_box(o, d, dims)[0])
    # any clearly-inside sample point along the ray implies a hit
    hi = np.array(dims, dtype=float) - 1
    for t in (1e-3, 1.0, 10.0, 1e3, 1e6):
        p = o[0] + t * d[0]
        if np.all(p > 1e-6) and np.all(p < hi - 1e-6):
            assert hit
