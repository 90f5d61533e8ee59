"""The machine emulator against an independent, plain-Python model of the digest's datapath.

The model below is written from the digest, not from the compiled loops: every plane's sample,
the LUT (pow, not the compiled loops' series), and the VCP as an explicit recursive tree over
n leaves padded to a full tree, children composited near to far.  The emulator must
agree with it for every sampling model, opacity model, K mode, table mode, word length
and arity, on a small oblique perspective scene with rays of both signs on every axis.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dse.config import load_machine
from dse.config.scene import SceneConfig
from dse.geometry import camera_from_config, setup_rays
from dse.machine.timing import vcp_depth
from dse.render.emulator import MachineEmulator, render_machine
from dse.render.transfer import build_transfer, delta_d_level_index, delta_d_level_values
from dse.render.volumes import Volume

DIMS = (12, 10, 9)


def _volume(seed=3):
    rng = np.random.default_rng(seed)
    data = rng.integers(0, 256, DIMS).astype(np.uint8)
    data[rng.random(DIMS) < 0.35] = 0          # some exactly transparent space
    return Volume(data=data)


def _scene(eye, transfer=None, **extra):
    t = transfer or {"color": [[0, 0, 0, 0], [90, 0.2, 0.6, 1.0], [255, 1.0, 0.8, 0.2]],
                     "opacity": [[0, 0.0], [40, 0.0], [200, 0.3], [255, 0.6]]}
    return SceneConfig.model_validate({
        "camera": {"eye": list(eye), "look_at": [5.5, 4.5, 4.0], "up": [0, 0, 1],
                   "fov_deg": 55.0},
        "volume": {"dims": list(DIMS)}, "transfer": t, **extra}, strict=False)


def _cfg(n=12, w=20, h=16, **over):
    return load_machine(None, [("volume.n", n), ("screen.width", w), ("screen.height", h)]
                        + [(k.replace("__", "."), v) for k, v in over.items()])


def _q(x, bits):
    if bits is None:
        return x
    s = float((1 << bits) - 1)
    return min(1.0, max(0.0, math.floor(x * s + 0.5) / s))


def _voxel(data, a, i, b, c):
    idx = [0, 0, 0]
    ib, ic = ((1, 2), (0, 2), (0, 1))[a]
    idx[a], idx[ib], idx[ic] = i, b, c
    if all(0 <= idx[k] < data.shape[k] for k in range(3)):
        return float(data[tuple(idx)])
    return 0.0


def _value(data, model, a, i, y, z):
    if model == "discrete":
        return int(_voxel(data, a, i, math.floor(y + 0.5), math.floor(z + 0.5)))
    fy, fz = math.floor(y), math.floor(z)
    x, w = y - fy, z - fz
    v0, v1 = _voxel(data, a, i, fy, fz), _voxel(data, a, i, fy + 1, fz)
    v2, v3 = _voxel(data, a, i, fy, fz + 1), _voxel(data, a, i, fy + 1, fz + 1)
    w0 = (1 - x) * (1 - w) - (2 * x * w if model == "bilinear_literal" else 0.0)
    val = w0 * v0 + x * (1 - w) * v1 + (1 - x) * w * v2 + x * w * v3
    return int(min(255, max(0, math.floor(val + 0.5))))


def reference_machine(cfg, scene, vol):
    """The digest's datapath, ray by ray, in plain Python."""
    cam = camera_from_config(scene.camera)
    w, h, n = cfg.screen.width, cfg.screen.height, cfg.volume.n
    rs = setup_rays(cam, w, h, vol.dims, cfg.rdp.culling)
    t = build_transfer(scene.transfer)
    lb, vb = cfg.lut.output_bits, cfg.vcp.datapath_bits
    levels = cfg.lut.delta_d_levels
    arity = cfg.vcp.arity
    nodes = cfg.vmu_nodes
    n_leaves = arity ** vcp_depth(nodes, arity)
    n_pass = -(-n // nodes)
    img = np.zeros((h * w, 3))
    for r in range(len(rs)):
        a, sg = int(rs.axis[r]), int(rs.sign[r])
        o_a, d_a = rs.origin[r, a], rs.direction[r, a]
        dd = rs.delta_d[r]
        if levels != "exact":
            dd = delta_d_level_values(levels)[delta_d_level_index(np.array([dd]), levels)[0]]
        vals = [_value(vol.data, cfg.vmu.interpolation, a, i, rs.entry[r, 0] + i * rs.step[r, 0],
                       rs.entry[r, 1] + i * rs.step[r, 1]) for i in range(n)]
        # One list of leaves per pass: pass k holds planes k nodes ... (k + 1) nodes - 1.
        leaves = [((0.0, 0.0, 0.0), 1.0)] * (n_leaves * n_pass)   # transparent padding
        for i in range(n):
            if not (i - o_a) / d_a > 0:
                continue                                     # behind the eye
            v = vals[i]
            if t.difference:
                j = i - sg
                idx = abs(v - (vals[j] if 0 <= j < n else 0))
            else:
                idx = v
            alpha = float(t.transparency[idx]) ** dd
            f = dd if t.premultiplied else 1.0 - alpha
            k_lut = [_q(float(t.color[v, k]) * f, lb) for k in range(3)]
            # The LUT's words enter the VCP as VCP words.
            kp, leaf = divmod(i, nodes)
            leaves[kp * n_leaves + leaf] = (tuple(_q(k, vb) for k in k_lut),
                                            _q(_q(alpha, lb), vb))

        def node(lo, size):
            if size == 1:
                return leaves[lo]
            step = size // arity
            kids = [node(lo + m * step, step) for m in range(arity)]
            if sg < 0:
                kids = kids[::-1]                            # nearer child first
            k, al = kids[0]
            for k2, al2 in kids[1:]:
                k = tuple(_q(k[c] + al * k2[c], vb) for c in range(3))
                al = _q(al * al2, vb)
            return k, al
        # The pass accumulator: the passes' roots near to far (one pass: the root itself).
        roots = [node(kp * n_leaves, n_leaves) for kp in range(n_pass)]
        if sg < 0:
            roots = roots[::-1]
        k, al = roots[0]
        for k2, al2 in roots[1:]:
            k = tuple(_q(k[c] + al * k2[c], vb) for c in range(3))
            al = _q(al * al2, vb)
        img[rs.pixel[r]] = k
    return img.reshape(h, w, 3)


EYES = [(30.0, -14.0, 17.0), (-14.0, 24.0, -9.0), (6.0, 3.0, 35.0), (5.5, 30.0, 4.0)]


@pytest.mark.parametrize("eye", EYES)
@pytest.mark.parametrize("model", ["discrete", "continuous", "bilinear_literal"])
def test_float64_emulator_equals_the_digest_datapath(eye, model):
    cfg = _cfg(vmu__interpolation=model)
    scene, vol = _scene(eye), _volume()
    got = render_machine(cfg, scene, vol).rgb
    want = reference_machine(cfg, scene, vol)
    assert np.max(np.abs(got - want)) < 1e-12
    assert np.count_nonzero(want) > 20


@pytest.mark.parametrize("over", [
    {"lut__output_bits": 8}, {"vcp__datapath_bits": 10},
    {"lut__output_bits": 12, "vcp__datapath_bits": 8},
    {"lut__output_bits": 8, "vcp__datapath_bits": 8, "vcp__arity": 3},
    {"vcp__datapath_bits": 6, "lut__delta_d_levels": 3},
])
@pytest.mark.parametrize("eye", EYES[:2])
def test_fixed_point_emulator_follows_the_vcp_tree(eye, over):
    cfg = _cfg(n=12, **over)
    scene, vol = _scene(eye), _volume()
    got = render_machine(cfg, scene, vol).rgb
    want = reference_machine(cfg, scene, vol)
    bits = min(b for b in (cfg.lut.output_bits, cfg.vcp.datapath_bits) if b is not None)
    lsb = 1.0 / ((1 << bits) - 1)
    # The compiled loops take alpha^d as exp(d log alpha), the model as pow: a rounding may
    # rarely land one word apart; everything else must be identical.
    assert np.max(np.abs(got - want)) <= 2 * lsb + 1e-12
    assert np.mean(np.abs(got - want) < 1e-12) > 0.98


@pytest.mark.parametrize("transfer", [
    {"color": [[0, 0, 0, 0], [255, 1, 0.5, 0.25]], "opacity": [[0, 0.0], [60, 0.05], [255, 0.4]],
     "model": "difference"},
    {"color": [[0, 0, 0, 0], [255, 0.02, 0.05, 0.01]], "opacity": [[0, 0.0], [255, 0.2]],
     "k_mode": "premultiplied"},
    {"color": [[0, 0.01, 0.02, 0.03], [255, 0.2, 0.1, 0.05]], "opacity": [[0, 0.01], [255, 0.2]]},
])
@pytest.mark.parametrize("model", ["discrete", "continuous"])
def test_opacity_models_k_modes_and_a_visible_value_zero(transfer, model):
    for eye in EYES[:2]:
        cfg = _cfg(n=14, vmu__interpolation=model)        # planes past the volume too
        scene, vol = _scene(eye, transfer), _volume(5)
        got = render_machine(cfg, scene, vol).rgb
        want = reference_machine(cfg, scene, vol)
        assert np.max(np.abs(got - want)) < 1e-12


@pytest.mark.parametrize("nodes,arity", [(4, 2), (5, 2), (3, 3), (1, 2)])
@pytest.mark.parametrize("eye", EYES[:3])
def test_a_folded_vmu_composites_pass_by_pass_then_the_passes(eye, nodes, arity):
    # n = 12 planes on `nodes` nodes: 3, 3, 4 and 12 passes (5 nodes: the last pass has
    # planes 10 and 11 only, the rest transparent padding).  In 8-bit words the order of
    # the compositing shows; the plain-Python datapath above composites each pass in a
    # tree and then the passes near to far.
    cfg = _cfg(n=12, vmu__nodes=nodes, vcp__arity=arity, vcp__datapath_bits=8)
    scene, vol = _scene(eye), _volume()
    img = render_machine(cfg, scene, vol)
    want = reference_machine(cfg, scene, vol)
    lsb = 1.0 / 255
    assert np.max(np.abs(img.rgb - want)) <= 2 * lsb + 1e-12
    assert np.mean(np.abs(img.rgb - want) < 1e-12) > 0.98
    assert "passes accumulated" in img.info["compositing"]


def test_in_fixed_point_the_folded_order_changes_some_pixels():
    # 5 nodes group the planes 0-4, 5-9, 10-11; the unfolded tree groups them in 8s:
    # rounding differs in a few pixels (measured: 7 to 13 of 320 per view), by one word.
    for eye in EYES[:3]:
        scene, vol = _scene(eye), _volume()
        folded = render_machine(_cfg(n=12, vmu__nodes=5, vcp__datapath_bits=8), scene, vol)
        flat = render_machine(_cfg(n=12, vcp__datapath_bits=8), scene, vol)
        diff = np.abs(folded.rgb - flat.rgb).max(axis=-1)
        assert 0 < np.count_nonzero(diff) < 0.1 * diff.size
        assert diff.max() <= 2 / 255 + 1e-12


def test_a_folded_vmu_changes_nothing_in_float64():
    for eye in EYES[:2]:
        scene, vol = _scene(eye), _volume()
        folded = MachineEmulator(_cfg(n=12, vmu__nodes=5), scene, vol, composite="tree")
        seq = MachineEmulator(_cfg(n=12), scene, vol, composite="sequential")
        assert np.max(np.abs(folded.render().rgb - seq.render().rgb)) <= 1e-12


def test_tree_and_sequential_orders_agree_in_float64():
    for eye in EYES:
        for n in (12, 13, 16):                               # 13: a padded tree
            cfg = _cfg(n=n, vmu__interpolation="continuous")
            scene, vol = _scene(eye), _volume()
            tree = MachineEmulator(cfg, scene, vol, composite="tree")
            seq = MachineEmulator(cfg, scene, vol, composite="sequential")
            assert tree.tree_order() and not seq.tree_order()
            assert np.max(np.abs(tree.render().rgb - seq.render().rgb)) <= 1e-12


def test_axis_aligned_parallel_view_equals_a_hand_computed_composite():
    # A 3 x 3 x 4 volume seen along +z in parallel projection: each pixel's ray passes
    # through the voxel centres of one column (x, y), so the discrete sample of plane z
    # is voxel (x, y, z) and Delta-d = 1.
    data = np.zeros((3, 3, 4), dtype=np.uint8)
    data[1, 1] = [51, 102, 0, 255]
    data[0, 2] = [255, 255, 255, 255]
    scene = SceneConfig.model_validate({
        "camera": {"eye": [1, 1, -10], "look_at": [1, 1, 0], "up": [0, 1, 0],
                   "projection": "parallel", "parallel_scale": 1.5},
        "volume": {"dims": [3, 3, 4]},
        "transfer": {"color": [[0, 0, 0, 0], [255, 1, 1, 1]],
                     "opacity": [[0, 0.0], [255, 0.5]]}}, strict=False)
    img = render_machine(_cfg(n=4, w=3, h=3), scene, Volume(data=data)).rgb

    def composite(values):
        p, t = 0.0, 1.0
        for v in values:
            c, alpha = v / 255, 1 - 0.5 * v / 255          # colour v/255, opacity v/510
            p += t * c * (1 - alpha)
            t *= alpha
        return p
    # r = f x up = (0,0,1) x (0,1,0) = (-1,0,0): column 0 sees x = 2; row 0 sees y = 2.
    assert img[1, 1, 0] == pytest.approx(composite([51, 102, 0, 255]), abs=1e-15)
    # c (1 - alpha) summed under the transparency in front: 0.2*0.1 + 0.9*0.4*0.2 + 0
    # + 0.9*0.8*1*1*0.5
    assert img[1, 1, 0] == pytest.approx(0.02 + 0.072 + 0.36, abs=1e-15)
    assert img[0, 2, 1] == pytest.approx(composite([255] * 4), abs=1e-15)
    assert img[0, 2, 1] == pytest.approx(0.5 + 0.25 + 0.125 + 0.0625, abs=1e-15)
    assert np.all(img[[0, 0, 1, 2, 2, 2, 1], [0, 1, 0, 0, 1, 2, 2]] == 0.0)


def test_samples_behind_the_eye_are_skipped():
    # The eye sits inside the volume, in an empty slab, between a bright slab behind it
    # and nothing in front: the machine must show black, not the slab behind.
    data = np.zeros((8, 8, 8), dtype=np.uint8)
    data[:, :, :3] = 255
    scene = SceneConfig.model_validate({
        "camera": {"eye": [3.5, 3.5, 4.2], "look_at": [3.5, 3.5, 20], "up": [0, 1, 0],
                   "fov_deg": 40.0},
        "volume": {"dims": [8, 8, 8]},
        "transfer": {"color": [[0, 0, 0, 0], [255, 1, 1, 1]], "opacity": [[0, 0], [255, 0.5]]}},
        strict=False)
    img = render_machine(_cfg(n=8, w=8, h=8), scene, Volume(data=data))
    assert img.rays_dispatched == 64 and np.all(img.rgb == 0.0)
    flipped = SceneConfig.model_validate({**scene.model_dump(),
                                          "camera": {**scene.camera.model_dump(),
                                                     "look_at": [3.5, 3.5, -20]}},
                                         strict=False)
    assert render_machine(_cfg(n=8, w=8, h=8), flipped, Volume(data=data)).rgb.min() > 0.3


def _bordered():
    """The test volume with its outer layer of voxels empty (as a CT scan's air)."""
    data = _volume().data.copy()
    data[[0, -1]] = 0
    data[:, [0, -1]] = 0
    data[:, :, [0, -1]] = 0
    return Volume(data=data)


def test_timing_only_settings_never_change_the_image():
    scene, vol = _scene(EYES[0]), _bordered()
    base = render_machine(_cfg(), scene, vol).rgb
    for over in ({"memory__cycle_ns": 25.0}, {"rdp__culling": False}, {"fifo__pvm_lut": 1},
                 {"fifo__lut_vcp": 64}, {"vcp__node_latency_ns": 400.0},
                 {"lut__latency_ns": 5.0}, {"vmu__nodes": 3}, {"vmu__split_banks": True},
                 {"host__load_volume": True}, {"rdp__ray_setup_ns": 1.0}):
        assert np.array_equal(render_machine(_cfg(**over), scene, vol).rgb, base), over


def test_culling_shows_the_half_voxel_rim_that_culled_rays_would_have_read():
    # Documented exception: the RDP's box is [0, n-1]^3 but a discrete sample reads voxel
    # floor(c + 0.5), so a dispatched ray passing within half a voxel outside the box
    # still reads a border voxel; culled, it is background.  Nothing else changes.
    scene, vol = _scene(EYES[0]), _volume()
    on = render_machine(_cfg(), scene, vol)
    off = render_machine(_cfg(rdp__culling=False), scene, vol)
    differ = np.any(on.rgb != off.rgb, axis=-1)
    assert differ.any()
    assert np.all(on.rgb[differ] == 0.0)                 # only culled pixels change
    hit = np.zeros(20 * 16, dtype=bool)
    rs = setup_rays(camera_from_config(scene.camera), 20, 16, DIMS, True)
    hit[rs.pixel] = True
    assert not np.any(differ.reshape(-1) & hit)


def test_culling_matters_only_when_value_zero_is_visible():
    # Documented exception: with a visible LUT entry for 0 a dispatched ray that misses
    # the volume composites n samples of 0; a culled one is background.
    fog = {"color": [[0, 0.5, 0.5, 0.5], [255, 1, 1, 1]], "opacity": [[0, 0.02], [255, 0.3]]}
    scene, vol = _scene(EYES[0], fog), _bordered()
    on = render_machine(_cfg(), scene, vol)
    off = render_machine(_cfg(rdp__culling=False), scene, vol)
    missed = on.rgb.sum(axis=-1) == 0
    assert missed.any() and on.rays_dispatched < off.rays_dispatched == 20 * 16
    assert np.all(off.rgb[missed] > 0)
    assert np.array_equal(on.rgb[~missed], off.rgb[~missed])


def test_approximations_are_off_by_default_and_measurably_close():
    scene, vol = _scene(EYES[0]), _volume()
    exact = render_machine(_cfg(), scene, vol).rgb
    for opts in ({"early_ray_termination": 0.99}, {"empty_space_skipping": 0.002}):
        approx = render_machine(_cfg(), _scene(EYES[0], render=opts), vol).rgb
        err = np.max(np.abs(approx - exact))
        assert 0 < err < 0.02, opts


def _boxed_volume(seed=5):
    """Content in the middle of a larger, exactly transparent volume (the content box and
    the skip grid both leap)."""
    rng = np.random.default_rng(seed)
    data = np.zeros((20, 18, 16), dtype=np.uint8)
    core = rng.integers(0, 256, (9, 8, 7)).astype(np.uint8)
    core[rng.random(core.shape) < 0.3] = 0
    data[6:15, 5:13, 4:11] = core
    data[1:3, 5:13, 4:11] = 255        # apart from the core: bilinear blends of it and 0
    return Volume(data=data)


@pytest.mark.parametrize("eye", [(45.0, -20.0, 27.0), (-25.0, 30.0, -12.0), (9.5, 8.5, 60.0),
                                 (12.0, 3.0, 9.0)])
@pytest.mark.parametrize("over", [{}, {"lut__delta_d_levels": 8},
                                  {"vmu__interpolation": "continuous"},
                                  {"vmu__interpolation": "continuous", "rdp__culling": False}])
@pytest.mark.parametrize("opacity", [[[0, 0.0], [40, 0.0], [200, 0.3], [255, 0.6]],
                                     # a band: blends of invisible values can be visible
                                     [[0, 0.0], [100, 0.0], [128, 0.5], [150, 0.0]]])
def test_fused_loop_equals_the_general_loop(eye, over, opacity):
    # The fused float64 loop (set-up inline, tiles of columns, content box, leaps)
    # against the general loop on the same rays; screens not a multiple of the tile.
    vol = _boxed_volume()
    scene = SceneConfig.model_validate({
        "camera": {"eye": list(eye), "look_at": [9.5, 8.5, 7.5], "up": [0, 1, 0] if eye[2] == 60.0
                   else [0, 0, 1], "fov_deg": 24.0},
        "volume": {"dims": [20, 18, 16]},
        "transfer": {"color": [[0, 0, 0, 0], [90, 0.2, 0.6, 1.0], [255, 1.0, 0.8, 0.2]],
                     "opacity": opacity}}, strict=False)
    cfg = _cfg(n=20, w=37, h=29, **over)
    fused = MachineEmulator(cfg, scene, vol, threads=2).render()
    general = MachineEmulator(cfg, scene, vol, loop="general").render()
    assert fused.info["loop"] == "fused float64" and general.info["loop"] == "general"
    assert fused.rays_dispatched == general.rays_dispatched
    assert fused.samples == general.samples
    tol = 0.0 if "lut__delta_d_levels" in over else 1e-13   # exact mode: series vs exp
    assert np.max(np.abs(fused.rgb - general.rgb)) <= tol
    seen = np.isfinite(general.z)
    assert np.array_equal(np.isfinite(fused.z), seen) and seen.sum() > 50
    assert np.array_equal(fused.z[seen], general.z[seen])
    assert np.count_nonzero(general.rgb) > 50
    one = MachineEmulator(cfg, scene, vol, threads=1).render()
    assert np.array_equal(one.rgb, fused.rgb) and np.array_equal(one.z, fused.z)


@pytest.mark.parametrize("model", ["discrete", "continuous"])
def test_rays_with_a_vanishing_in_plane_step_are_sampled(model):
    # The centre column of an odd screen looks along x with d_y ~ 1e-302: its plane
    # range once overflowed an int and came out empty (a black column).
    vol = _volume()
    scene = SceneConfig.model_validate({
        "camera": {"eye": [-30.0, 1e-300, 4.0], "look_at": [5.5, 0.0, 4.0], "up": [0, 0, 1],
                   "fov_deg": 40.0},
        "volume": {"dims": list(DIMS)},
        "transfer": {"color": [[0, 1, 1, 1], [255, 1, 1, 1]],
                     "opacity": [[0, 0.0], [1, 0.2], [255, 0.2]]}}, strict=False)
    cfg = _cfg(w=21, h=15, vmu__interpolation=model)
    want = reference_machine(cfg, scene, vol)
    assert np.count_nonzero(want[:, 10]) > 5                 # the centre column shows
    for loop in ("auto", "general"):
        got = MachineEmulator(cfg, scene, vol, loop=loop).render().rgb
        assert np.max(np.abs(got - want)) < 1e-12
