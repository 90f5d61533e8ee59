"""Numerical stress of the renderer: extreme opacities, jumps, eye inside, odd n, thin volumes.

Fixed point: the VCP tree and the sequential order are each within the bound of
docs/stress.md of the exact (float64) composite of the same LUT words,
B(m, b) = (m - 1) u (1 + m u), u = 1 / (2^b - 1), m = samples on the ray (<= n).
"""

from __future__ import annotations

import numpy as np
import pytest

from dse.config import load_machine
from dse.config.scene import SceneConfig
from dse.errors import InputError
from dse.render.emulator import MachineEmulator, check_fits
from dse.render.reference import render_reference
from dse.render.volumes import Volume
from dse.stress.fixedpoint import fixed_point_bound, fixed_point_errors

WHITE = [[0, 1, 1, 1], [255, 1, 1, 1]]


def _scene(dims, eye, look_at, opacity, color=WHITE, fov=40.0, up=(0, 0, 1), **cam):
    return SceneConfig.model_validate({
        "camera": {"eye": list(eye), "look_at": list(look_at), "up": list(up),
                   "fov_deg": fov, **cam},
        "volume": {"dims": list(dims)},
        "transfer": {"color": color, "opacity": opacity}}, strict=False)


def _cfg(n, w=12, h=10, **over):
    return load_machine(None, [("volume.n", n), ("vmu.nodes", n), ("screen.width", w),
                               ("screen.height", h)] + list(over.items()))


def _finite_in_range(img, hi=1.0):
    assert np.all(np.isfinite(img.rgb)), "NaN or Inf in the image"
    assert img.rgb.min() >= 0.0 and img.rgb.max() <= hi + 1e-12


UNIFORM = Volume(data=np.full((10, 9, 8), 200, dtype=np.uint8))


@pytest.mark.parametrize("bits", [None, 8, 16])
def test_extreme_opacities_give_finite_monotone_images(bits):
    dims, means = UNIFORM.dims, []
    for o in (0.0, 1e-300, 0.5, 1.0 - 1e-16, 1.0):
        scene = _scene(dims, (4.5, -25, 3.5), (4.5, 4, 3.5), [[0, o], [255, o]])
        cfg = _cfg(10, **({} if bits is None else {"lut.output_bits": bits,
                                                   "vcp.datapath_bits": bits}))
        for img in (MachineEmulator(cfg, scene, UNIFORM, composite="tree").render(),
                    MachineEmulator(cfg, scene, UNIFORM, composite="sequential").render(),
                    render_reference(scene, UNIFORM, 12, 10)):
            _finite_in_range(img)
        img = MachineEmulator(cfg, scene, UNIFORM).render()
        hit = img.z < np.inf if o > 0 else None
        if o == 0.0:
            assert np.all(img.rgb == 0.0)           # exactly transparent: exactly nothing
        if o == 1.0:
            assert np.any(hit) and np.all(img.rgb[hit] == 1.0)   # opaque white: exactly 1
        means.append(img.rgb.mean())
    assert all(a <= b + 1e-15 for a, b in zip(means, means[1:])), means


@pytest.mark.parametrize("jump", [(100, 101), (0, 1), (254, 255)])
def test_transfer_functions_with_jumps(jump):
    rng = np.random.default_rng(7)
    vol = Volume(data=rng.integers(0, 256, (11, 10, 9)).astype(np.uint8))
    a, b = jump
    scene = _scene(vol.dims, (30, -20, 15), (5, 4.5, 4), [[a, 0.0], [b, 1.0]],
                   color=[[a, 0, 0, 0], [b, 1, 0.5, 0.25]])
    for over in ({}, {"vcp.datapath_bits": 10, "lut.output_bits": 10},
                 {"vmu.interpolation": "continuous"}, {"lut.delta_d_levels": 4}):
        cfg = _cfg(11, **over)
        _finite_in_range(MachineEmulator(cfg, scene, vol).render())
    _finite_in_range(render_reference(scene, vol, 12, 10))


@pytest.mark.parametrize("n", [2, 3, 5, 7, 17, 31, 64, 100, 129, 255, 300])
def test_tree_and_sequential_agree_in_float64_for_odd_n(n):
    rng = np.random.default_rng(n)
    e = min(n, 12)
    vol = Volume(data=rng.integers(0, 256, (e, max(2, e - 1), max(2, e - 2))).astype(np.uint8))
    scene = _scene(vol.dims, (-2.5 * e, -1.5 * e, 2 * e), [(d - 1) / 2 for d in vol.dims],
                   [[0, 0.0], [255, 0.4]], color=[[0, 0, 0, 0], [255, 1, 0.7, 0.3]])
    for arity in (2, 3, 4):
        cfg = _cfg(n, **{"vcp.arity": arity})
        tree = MachineEmulator(cfg, scene, vol, composite="tree").render()
        seq = MachineEmulator(cfg, scene, vol, composite="sequential").render()
        _finite_in_range(tree)
        assert np.max(np.abs(tree.rgb - seq.rgb)) <= 1e-12


@pytest.mark.parametrize("bits", [8, 10, 12, 16])
@pytest.mark.parametrize("n", [8, 13, 64, 100, 256])
def test_fixed_point_tree_and_sequential_within_the_derived_bound(bits, n):
    err = fixed_point_errors(n, bits, w=10, h=8)
    bound = fixed_point_bound(n, bits)
    assert err["tree_vs_exact"] <= bound and err["sequential_vs_exact"] <= bound
    assert err["tree_vs_sequential"] <= 2 * bound
    assert err["rays"] > 0 and err["max_samples"] >= 2


def test_the_fixed_point_bound_is_derived_not_chosen():
    # B(m, b) = (m - 1) u (1 + m u): zero for one sample, halved by every bit.
    assert fixed_point_bound(1, 8) == 0.0
    u = 1 / 255
    assert fixed_point_bound(10, 8) == pytest.approx(9 * u * (1 + 10 * u))
    assert fixed_point_bound(64, 16) < fixed_point_bound(64, 12) < fixed_point_bound(64, 8)


@pytest.mark.parametrize("bits", [None, 8])
@pytest.mark.parametrize("projection", ["perspective", "parallel"])
def test_eye_inside_the_volume_composites_nothing_behind_it(bits, projection):
    # Opaque white voxels fill x <= 9, the rest is empty; the eye sits at x = 12.5 inside
    # the volume looking towards +x.  Any sample behind the eye would light the pixel.
    data = np.zeros((24, 16, 16), dtype=np.uint8)
    data[:10] = 255
    vol = Volume(data=data)
    cam = {"projection": projection, "parallel_scale": 3.0} if projection == "parallel" else {}
    scene = _scene(vol.dims, (12.5, 7.5, 7.5), (20, 7.5, 7.5), [[0, 0.0], [254, 0.0],
                                                              [255, 1.0]], **cam)
    over = {} if bits is None else {"lut.output_bits": bits, "vcp.datapath_bits": bits}
    for culling in (True, False):
        cfg = _cfg(24, **over, **{"rdp.culling": culling})
        for comp in ("tree", "sequential"):
            img = MachineEmulator(cfg, scene, vol, composite=comp).render()
            _finite_in_range(img)
            assert np.all(img.rgb == 0.0), f"{comp}: a sample behind the eye was composited"
    assert np.all(render_reference(scene, vol, 12, 10).rgb == 0.0)
    # The same view turned round sees the slab: the test can fail.
    back = _scene(vol.dims, (12.5, 7.5, 7.5), (2, 7.5, 7.5), scene.transfer.opacity, **cam)
    assert MachineEmulator(_cfg(24, **over), back, vol).render().rgb.min() > 0.5


@pytest.mark.parametrize("dims", [(2, 30, 30), (30, 2, 30), (30, 30, 2), (2, 2, 30)])
def test_thin_volumes(dims):
    rng = np.random.default_rng(1)
    vol = Volume(data=rng.integers(0, 256, dims).astype(np.uint8))
    c = [(d - 1) / 2 for d in dims]
    for eye in ((c[0] + 40, c[1] - 25, c[2] + 30), (c[0] + 1e-3, c[1], c[2] + 60),
                (c[0] + 60, c[1] + 0.0, c[2] + 1e-9)):
        scene = _scene(dims, eye, c, [[0, 0.0], [255, 1.0]], up=(0, 1, 0))
        for over in ({}, {"vcp.datapath_bits": 8, "lut.output_bits": 8}):
            img = MachineEmulator(_cfg(30, **over), scene, vol).render()
            _finite_in_range(img)
        _finite_in_range(render_reference(scene, vol, 12, 10))


def test_n_of_one_refuses_every_volume_cleanly():
    with pytest.raises(InputError, match="volume.n = 1"):
        check_fits((2, 2, 2), _cfg(1))


def test_screens_too_large_to_render_are_refused_before_allocation():
    import tracemalloc
    tracemalloc.start()
    try:
        with pytest.raises(InputError, match=r"100000x100000 image needs about .*bytes"):
            check_fits((8, 8, 8), _cfg(8, w=100_000, h=100_000))
        with pytest.raises(InputError, match="bytes"):
            render_reference(_scene((8, 8, 8), (3, -20, 3), (3, 3, 3), [[0, 0.5]]),
                             Volume(data=np.zeros((8, 8, 8), np.uint8)), 100_000, 100_000)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 50 << 20
