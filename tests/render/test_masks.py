"""The VMU's mask bits (``dse.render.masks``): voxel centres decide, and a masked voxel
renders as empty space."""

from __future__ import annotations

import numpy as np

from dse.config import load_machine
from dse.render.masks import mask_bits


def test_masks_select_voxel_centres(small_scene):
    scene = small_scene(masks=[{"type": "plane", "point": [3, 0, 0], "normal": [1, 0, 0]},
                               {"type": "box", "lo": [0, 0, 0], "hi": [1, 1, 1]}])
    m = mask_bits((8, 8, 8), scene.masks)
    assert m[4:].all() and not m[3, 5, 5]                 # x > 3 masked, x = 3 kept
    assert m[:2, :2, :2].all() and not m[2, 0, 0]
    inv = small_scene(masks=[{"type": "box", "lo": [2, 2, 2], "hi": [5, 5, 5], "invert": True}])
    mi = mask_bits((8, 8, 8), inv.masks)
    assert not mi[2:6, 2:6, 2:6].any() and mi.sum() == 512 - 64


def test_masked_voxels_render_as_empty_space(small_scene):
    from dse.render.emulator import render_machine
    from dse.render.volumes import Volume
    data = np.full((8, 8, 8), 200, np.uint8)
    tf = {"color": [[0, 0, 0, 0], [255, 1, 1, 1]], "opacity": [[0, 0], [255, 0.2]]}
    cfg = load_machine(None, [("volume.n", 8), ("screen.width", 16), ("screen.height", 16)])
    cut = data.copy()
    cut[4:] = 0
    cut_plane = {"type": "plane", "point": [3.5, 0, 0], "normal": [1, 0, 0]}
    a = render_machine(cfg, small_scene(transfer=tf, masks=[cut_plane]), Volume(data=data)).rgb
    b = render_machine(cfg, small_scene(transfer=tf), Volume(data=cut)).rgb
    assert np.array_equal(a, b) and a.max() > 0
