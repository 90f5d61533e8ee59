"""The SP's filters (``dse.render.sp``): depth-gradient shading and histogram equalisation."""

from __future__ import annotations

import math

import numpy as np

from dse.geometry import camera_from_config
from dse.render.sp import depth_gradient_shading, histogram_equalize


def test_depth_shading_leaves_a_plane_facing_the_eye_lit_and_darkens_a_tilted_one(small_scene):
    cam = camera_from_config(small_scene(camera={"eye": [0, 0, 50], "look_at": [0, 0, 0],
                                                 "up": [0, 1, 0], "projection": "parallel",
                                                 "parallel_scale": 8.0}).camera)
    rgb = np.full((16, 16, 3), 0.5)
    flat = np.full((16, 16), 50.0)
    assert np.allclose(depth_gradient_shading(rgb, flat, cam, 0.2, (0, 0, 1)), 0.5)
    tilted = 50.0 + np.tile(np.arange(16.0), (16, 1))    # 1 world unit per pixel in x
    out = depth_gradient_shading(rgb, tilted, cam, 0.2, (0, 0, 1))
    assert np.allclose(out, 0.5 * (0.2 + 0.8 / math.sqrt(2)))
    none = np.full((16, 16), np.inf)
    assert np.array_equal(depth_gradient_shading(rgb, none, cam, 0.2, (0, 0, 1)), rgb)


def test_histogram_equalisation_spreads_luminance_and_keeps_black():
    rng = np.random.default_rng(2)
    y = rng.random((32, 32)) * 0.2 + 0.1                 # a dim, narrow histogram
    rgb = np.repeat(y[..., None], 3, axis=-1)
    rgb[:4] = 0.0
    out = histogram_equalize(rgb)
    assert np.all(out[:4] == 0.0)
    lum = out[4:] @ np.array([0.2126, 0.7152, 0.0722])
    assert lum.min() < 0.02 and lum.max() > 0.98
    assert np.all(np.diff(np.sort(lum.ravel())) >= -1e-12)   # order preserved
