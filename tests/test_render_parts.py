"""The renderer's pieces: configs, generators, transfer tables, masks, fixed point, SP, leaping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dse.config import MachineConfig, load_machine
from dse.config.base import validate
from dse.config.scene import MarschnerLobbParams, SceneConfig, SphereParams
from dse.errors import InputError
from dse.geometry import camera_from_config, setup_rays
from dse.machine.timing import machine_timing
from dse.render.fixedpoint import quantize, word_scale
from dse.render.masks import mask_bits
from dse.render.sp import depth_gradient_shading, histogram_equalize
from dse.render.synthetic import generate, marschner_lobb_field
from dse.render.transfer import (SQRT3, build_transfer, delta_d_level_index,
                                 delta_d_level_values)

from conftest import MODELS

CAM = {"eye": [40, -30, 20], "look_at": [7, 7, 7]}


def _scene(**kw):
    return validate(SceneConfig, {"camera": CAM, "volume": {"dims": [8, 8, 8]}, **kw}, "s.yaml")


# ----------------------------------------------------------------------------- configs

def test_new_machine_keys_default_to_the_model_file():
    a = load_machine(MODELS / "akashi92.yaml")
    b = MachineConfig()
    for part in ("lut", "vcp", "vmu"):
        assert getattr(a, part) == getattr(b, part)
    assert b.lut.delta_d_levels == "exact" and b.lut.output_bits is None
    assert b.vcp.datapath_bits is None


@pytest.mark.parametrize("over, needle", [
    (("lut.delta_d_levels", 0), 'must be an integer in 1 ... 4096 or "exact"'),
    (("lut.delta_d_levels", "many"), 'must be an integer in 1 ... 4096 or "exact"'),
    (("lut.output_bits", 1), "must be >= 2"),
    (("vcp.datapath_bits", 40), "must be <= 24"),
    (("vmu.interpolation", "cubic"), "must be one of"),
])
def test_bad_renderer_machine_keys(over, needle):
    with pytest.raises(InputError, match=needle):
        load_machine(None, [over])


def test_literal_formula_is_timed_like_the_continuous_model():
    c = machine_timing(load_machine(None, [("vmu.interpolation", "continuous")]))
    lit = machine_timing(load_machine(None, [("vmu.interpolation", "bilinear_literal")]))
    assert lit == c and c.pvm_cycles_per_ray == 4 * 1


@pytest.mark.parametrize("volume, needle", [
    ({"synthetic": "sphere", "size": 8, "params": {"radios": 2}}, "volume.params.radios"),
    ({"synthetic": "blobs", "size": 8, "params": {"sigma_min": 0.5, "sigma_max": 0.1}},
     "volume.params.sigma_min = 0.5: must be <= sigma_max"),
    ({"synthetic": "torus", "size": 8}, "unknown generator; known: blobs, marschner-lobb"),
    ({"synthetic": "sphere", "size": [8, 8, 1]}, "every edge must be in 2 ... 4096"),
    ({"path": "pyvista-examples:../etc/passwd"}, "plain file name"),
])
def test_bad_volume_sources(volume, needle):
    with pytest.raises(InputError, match=needle):
        validate(SceneConfig, {"camera": CAM, "volume": volume}, "s.yaml")


@pytest.mark.parametrize("extra, needle", [
    ({"masks": [{"type": "plane", "point": [0, 0, 0]}]}, "masks[0].normal: is required"),
    ({"masks": [{"type": "box", "lo": [0, 0, 5], "hi": [1, 1, 1]}]}, "masks[0].lo"),
    ({"masks": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 0]}]}, "zero vector"),
    ({"masks": [{"type": "plane", "point": [0, 0, 0], "normal": [1, 0, 0], "lo": [0, 0, 0]}]},
     "does not belong to a plane mask"),
    ({"sp": {"ambient": 1.5}}, "sp.ambient = 1.5: must be <= 1"),
    ({"render": {"early_ray_termination": 0}}, "must be > 0"),
    ({"render": {"reference_step": 2}}, "render.reference_step = 2: must be <= 1"),
])
def test_bad_masks_filters_and_options(extra, needle):
    with pytest.raises(InputError) as e:
        _scene(**extra)
    assert needle in str(e.value)


# ----------------------------------------------------------------------------- generators

def test_sphere_generator_follows_its_parameters():
    v = generate("sphere", (33, 33, 33), SphereParams(radius=10.0, edge_width=2.0))
    assert v[16, 16, 16] == 255 and v[0, 0, 0] == 0
    assert v[16, 16, 16 + 9] == 255 and v[16, 16, 16 + 11] == 0      # edge ramp 9 ... 11
    assert v[16, 16, 26] == 128                                      # r = 10: halfway (127.5)


def test_blobs_are_reproducible_from_their_seed():
    from dse.config.scene import BlobsParams
    a = generate("blobs", (20, 20, 20), BlobsParams(seed=4))
    assert np.array_equal(a, generate("blobs", (20, 20, 20), BlobsParams(seed=4)))
    assert not np.array_equal(a, generate("blobs", (20, 20, 20), BlobsParams(seed=5)))
    assert a.max() == 255


def test_marschner_lobb_samples_the_published_formula():
    v = generate("marschner-lobb", (41, 41, 41), MarschnerLobbParams())
    x = y = z = np.linspace(-1, 1, 41)
    i, j, k = 5, 30, 17
    rho = (1 - math.sin(math.pi * z[k] / 2) + 0.25 * (1 + math.cos(
        2 * math.pi * 6 * math.cos(math.pi * math.hypot(x[i], y[j]) / 2)))) / 2.5
    assert v[i, j, k] == math.floor(255 * rho + 0.5)
    assert marschner_lobb_field(0.0, 0.0, -1.0) == pytest.approx(1.0)


# ----------------------------------------------------------------------------- transfer

def test_lut_holds_transparency_at_integer_values():
    t = build_transfer(_scene(transfer={"color": [[0, 0, 0, 0], [100, 1, 0.5, 0]],
                                        "opacity": [[50, 0.0], [150, 0.5]]}).transfer)
    assert t.transparency[0] == 1.0 and t.transparency[100] == 0.75
    assert t.transparency[255] == 0.5 and t.color[50, 0] == 0.5 and t.color[200, 1] == 0.5
    assert t.zero_is_null and t.null_alpha[50] and not t.null_alpha[51]


def test_delta_d_tables_are_bin_centres_over_1_to_sqrt3():
    assert delta_d_level_values(1)[0] == pytest.approx((1 + SQRT3) / 2)
    v = delta_d_level_values(4)
    assert np.allclose(np.diff(v), (SQRT3 - 1) / 4)
    idx = delta_d_level_index(np.array([1.0, 1.1829, 1.1831, SQRT3, SQRT3 + 1e-12]), 4)
    assert list(idx) == [0, 0, 1, 3, 3]


# ----------------------------------------------------------------------------- masks

def test_masks_select_voxel_centres():
    scene = _scene(masks=[{"type": "plane", "point": [3, 0, 0], "normal": [1, 0, 0]},
                          {"type": "box", "lo": [0, 0, 0], "hi": [1, 1, 1]}])
    m = mask_bits((8, 8, 8), scene.masks)
    assert m[4:].all() and not m[3, 5, 5]                 # x > 3 masked, x = 3 kept
    assert m[:2, :2, :2].all() and not m[2, 0, 0]
    inv = _scene(masks=[{"type": "box", "lo": [2, 2, 2], "hi": [5, 5, 5], "invert": True}])
    mi = mask_bits((8, 8, 8), inv.masks)
    assert not mi[2:6, 2:6, 2:6].any() and mi.sum() == 512 - 64


def test_masked_voxels_render_as_empty_space():
    from dse.render.emulator import render_machine
    from dse.render.volumes import Volume
    data = np.full((8, 8, 8), 200, np.uint8)
    tf = {"color": [[0, 0, 0, 0], [255, 1, 1, 1]], "opacity": [[0, 0], [255, 0.2]]}
    cfg = load_machine(None, [("volume.n", 8), ("screen.width", 16), ("screen.height", 16)])
    cut = data.copy()
    cut[4:] = 0
    a = render_machine(cfg, _scene(transfer=tf, masks=[{"type": "plane", "point": [3.5, 0, 0],
                                                         "normal": [1, 0, 0]}]),
                       Volume(data=data)).rgb
    b = render_machine(cfg, _scene(transfer=tf), Volume(data=cut)).rgb
    assert np.array_equal(a, b) and a.max() > 0


# ----------------------------------------------------------------------------- fixed point

def test_words_keep_0_and_1_exact_and_round_to_nearest():
    assert word_scale(None) == 0.0 and word_scale(8) == 255.0
    q = quantize(np.array([0.0, 1.0, 0.5, 1 / 255 * 0.49, 1 / 255 * 0.51, 1.2, -0.1]), 8)
    assert list(q) == [0.0, 1.0, 128 / 255, 0.0, 1 / 255, 1.0, 0.0]
    x = np.random.default_rng(0).random(1000)
    for b in (8, 12, 16):
        assert np.max(np.abs(quantize(x, b) - x)) <= 0.5 / (2 ** b - 1) + 1e-15


# ----------------------------------------------------------------------------- SP filters

def test_depth_shading_leaves_a_plane_facing_the_eye_lit_and_darkens_a_tilted_one():
    cam = camera_from_config(_scene(camera={"eye": [0, 0, 50], "look_at": [0, 0, 0],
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


# ----------------------------------------------------------------------------- set-up, leaping

def test_banded_ray_setup_equals_the_whole_screen():
    cam = camera_from_config(_scene().camera)
    whole = setup_rays(cam, 20, 12, (8, 8, 8), True)
    parts = [setup_rays(cam, 20, 12, (8, 8, 8), True, slice(q, q + 5)) for q in (0, 5, 10)]
    assert np.array_equal(np.concatenate([p.pixel for p in parts]), whole.pixel)
    assert np.array_equal(np.concatenate([p.entry for p in parts]), whole.entry)


def test_leaping_over_empty_space_is_exact():
    from dse.render.emulator import MachineEmulator
    from dse.render.volumes import Volume
    data = np.zeros((40, 40, 40), np.uint8)
    data[17:23, 5:35, 18:21] = 180                         # a thin slab in empty space
    data[30, 30, 30] = 255
    tf = {"color": [[0, 0, 0, 0], [255, 1, 0.5, 0.2]], "opacity": [[0, 0], [255, 0.3]]}
    scene = validate(SceneConfig, {"camera": {"eye": [130, -90, 70], "look_at": [20, 20, 20]},
                                   "volume": {"dims": [40, 40, 40]}, "transfer": tf}, "s.yaml")
    for model in ("discrete", "continuous"):
        cfg = load_machine(None, [("volume.n", 40), ("screen.width", 40),
                                  ("screen.height", 32), ("vmu.interpolation", model)])
        em = MachineEmulator(cfg, scene, Volume(data=data))
        assert em.skips[0].max() > 4                        # it does leap
        fast = em.render().rgb
        tree = MachineEmulator(cfg, scene, Volume(data=data), composite="tree").render().rgb
        assert np.max(np.abs(fast - tree)) < 1e-12 and fast.max() > 0.1


def test_content_box_bounds_the_voxels_that_are_not_transparent():
    from dse.render.leap import content_box
    null_v = np.zeros(256, dtype=bool)
    null_v[:10] = True                                   # values 0 ... 9 are transparent
    data = np.zeros((7, 6, 5), dtype=np.uint8)
    data[1, 2, 3] = 200
    data[4, 5, 1] = 10
    data[6, 0, 0] = 9                                    # transparent: outside the box
    assert content_box(data, "discrete", null_v, True).tolist() == [1, 2, 1, 4, 5, 3]
    empty = content_box(np.full((3, 3, 3), 5, np.uint8), "discrete", null_v, True)
    assert empty[0] > empty[3]                           # nothing to sample
    # Value 0 visible: samples outside the volume read it, so nothing may be clipped.
    assert content_box(data, "discrete", np.zeros(256, dtype=bool), False)[0] == -np.inf
    assert content_box(data, "bilinear_literal", null_v, True)[0] == -np.inf
    full = data.copy()
    full[0, 0, 0] = full[-1, -1, -1] = 99            # content from corner to corner
    assert content_box(full, "discrete", null_v, True)[0] == -np.inf


def test_content_box_of_the_bilinear_model_holds_visible_blends_of_invisible_values():
    # Opacity only in a band (values 100 ... 150): voxels 0 and 255 are both invisible,
    # but the bilinear value between them crosses the band.
    from dse.render.leap import content_box
    null_v = np.ones(256, dtype=bool)
    null_v[100:151] = False
    data = np.zeros((6, 6, 6), dtype=np.uint8)
    data[3, 2, 4] = 255
    none = content_box(data, "discrete", null_v, True)
    assert none[0] > none[3]                                       # nothing visible ...
    box = content_box(data, "continuous", null_v, True)            # ... but blends are:
    assert box.tolist() == [2, 1, 3, 4, 3, 5]       # the voxels of the cells around it


def _small_emulator():
    from dse.render.emulator import MachineEmulator
    from dse.render.volumes import synthetic_volume
    scene = SceneConfig.model_validate({
        "camera": {"eye": [60.0, -45.0, 30.0], "look_at": [15.5, 15.5, 15.5]},
        "volume": {"synthetic": "blobs", "size": 32},
        "transfer": {"color": [[0, 0, 0, 0], [255, 1, 1, 1]],
                     "opacity": [[0, 0.0], [30, 0.0], [255, 0.3]]}}, strict=False)
    cfg = load_machine(None, [("volume.n", 32), ("screen.width", 48), ("screen.height", 40)])
    return MachineEmulator(cfg, scene, synthetic_volume(scene.volume), threads=2)


def _render_sum_in_child(queue):
    queue.put(float(_small_emulator().render().rgb.sum()))


def test_the_kept_render_threads_survive_a_fork_and_a_render_from_inside_them():
    # The thread pool lives for the process: a forked child (fork start method) must not
    # wait on its parent's threads, and a render run inside a pool thread runs serially.
    import multiprocessing
    from dse.render.emulator import _pool
    em = _small_emulator()
    want = float(em.render().rgb.sum())
    assert want > 0
    assert _pool(2).submit(lambda: float(em.render().rgb.sum())).result(timeout=60) == want
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_render_sum_in_child, args=(queue,))
    child.start()
    child.join(120)
    assert child.exitcode == 0
    assert queue.get(timeout=10) == want
