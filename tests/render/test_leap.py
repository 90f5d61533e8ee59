"""Empty-space leaping (``dse.render.leap``): exact, and the content box that bounds it."""

from __future__ import annotations

import numpy as np

from dse.config import load_machine
from dse.config.base import validate
from dse.config.scene import SceneConfig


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
