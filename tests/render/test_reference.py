"""The reference renderer: converged, analytically right, and in agreement with VTK."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dse.config import load_scene
from dse.config.scene import SceneConfig
from dse.geometry import camera_from_config
from dse.io.images import compare_images
from dse.io.volume import read_scene_volume
from dse.render.reference import render_reference
from dse.render.transfer import build_transfer
from dse.render.volumes import Volume

def _load(scenes_dir, name):
    """(scene, volume) of the shipped scene ``name``."""
    path = scenes_dir / f"{name}.yaml"
    scene = load_scene(path)
    return scene, read_scene_volume(scene, str(path), path.parent)


@pytest.mark.parametrize("name", ["sphere", "blobs", "marschner-lobb"])
def test_reference_step_is_converged_to_60_db(scenes_dir, name):
    scene, vol = _load(scenes_dir, name)
    h = scene.render.reference_step
    a = render_reference(scene, vol, 96, 72, step=h).rgb
    b = render_reference(scene, vol, 96, 72, step=h / 2).rgb
    assert compare_images(a, b, flip=False).psnr_db >= 60.0
    assert a.max() > 0.05                                 # something is on screen


def test_constant_slab_matches_the_closed_form():
    # A constant volume seen along +x in parallel projection: each ray crosses the box
    # over length n - 1, so P = c (1 - (1 - opacity)^(n - 1)) exactly.
    n, c, op = 16, 0.7, 0.05
    scene = SceneConfig.model_validate({
        "camera": {"eye": [-20, 7.5, 7.5], "look_at": [7.5, 7.5, 7.5], "up": [0, 0, 1],
                   "projection": "parallel", "parallel_scale": 4.0},
        "volume": {"dims": [n, n, n]},
        "transfer": {"color": [[0, c, c, c]], "opacity": [[0, op]]}}, strict=False)
    img = render_reference(scene, Volume(data=np.full((n, n, n), 90, np.uint8)), 8, 8)
    expected = c * (1 - (1 - op) ** (n - 1))
    assert np.allclose(img.rgb, expected, rtol=0, atol=1e-12)
    # Z: the first step's midpoint, 20 (box entry) + h/2 with h = 15 / 60.
    assert np.allclose(img.z, 20.125, rtol=0, atol=1e-12)


def test_premultiplied_mode_integrates_colour_per_unit_length():
    n, c = 11, 0.01
    scene = SceneConfig.model_validate({
        "camera": {"eye": [-20, 5, 5], "look_at": [5, 5, 5], "up": [0, 0, 1],
                   "projection": "parallel", "parallel_scale": 2.0},
        "volume": {"dims": [n, n, n]},
        "transfer": {"color": [[0, c, c, c]], "opacity": [[0, 0.0]],
                     "k_mode": "premultiplied"}}, strict=False)
    img = render_reference(scene, Volume(data=np.full((n, n, n), 7, np.uint8)), 4, 4)
    assert np.allclose(img.rgb, c * (n - 1), atol=1e-12)     # no absorption: c * length


def test_transfer_functions_are_the_control_points_not_a_table():
    # Between integer voxel values the reference uses the control-point function itself.
    t = build_transfer(SceneConfig.model_validate({
        "camera": {"eye": [0, 0, 9], "look_at": [0, 0, 0], "up": [0, 1, 0]},
        "volume": {"dims": [2, 2, 2]},
        "transfer": {"color": [[0, 0, 0, 0], [10.5, 1, 0, 0], [255, 1, 1, 1]],
                     "opacity": [[0, 0], [255, 1]]}}, strict=False).transfer)
    from dse.render.transfer import eval_color
    assert eval_color(t.color_points, 10.5)[0] == pytest.approx(1.0)
    assert t.color[10, 0] == pytest.approx(10 / 10.5) and t.color[11, 0] == 1.0


@pytest.mark.slow
@pytest.mark.parametrize("name, sample_distance", [("sphere", 0.5), ("blobs", 0.5),
                                                   ("marschner-lobb", 0.25)])
def test_reference_agrees_with_vtk_gpu_ray_caster(scenes_dir, name, sample_distance):
    from dse.render.vtkref import render_vtk
    scene, vol = _load(scenes_dir, name)
    w, h = 160, 120
    ref = render_reference(scene, vol, w, h).rgb
    vtk_img = render_vtk(vol.data, build_transfer(scene.transfer),
                         camera_from_config(scene.camera), w, h, "gpu", sample_distance)
    err = compare_images(vtk_img, ref)
    assert err.psnr_db >= 45.0, err
    assert err.nan_count == 0 and math.isfinite(err.max_error)
