"""Golden machine images of the shipped small scenes (``pytest --update-golden`` rewrites them)."""

from __future__ import annotations

import numpy as np
import pytest

from dse.config import load_machine, load_scene
from dse.io.images import read_image, write_exr
from dse.io.volume import read_scene_volume
from dse.render.emulator import render_machine

CASES = [(scene, model) for scene in ("sphere", "blobs", "marschner-lobb")
         for model in ("discrete", "continuous")]


@pytest.mark.parametrize("scene_name, model", CASES)
def test_machine_image_matches_its_golden_image(scene_name, model, update_golden, scenes_dir,
                                                golden_dir):
    path = scenes_dir / f"{scene_name}.yaml"
    scene = load_scene(path)
    vol = read_scene_volume(scene, str(path), path.parent)
    cfg = load_machine(None, [("volume.n", 128), ("screen.width", 40), ("screen.height", 32),
                              ("vmu.interpolation", model)])
    img = render_machine(cfg, scene, vol).rgb
    golden = golden_dir / "render" / f"{scene_name}-{model}.exr"
    if update_golden:
        golden.parent.mkdir(parents=True, exist_ok=True)
        write_exr(golden, img)
        return
    assert golden.exists(), f"{golden} missing: run pytest --update-golden once"
    want = read_image(golden)
    assert img.shape == want.shape
    # Stored as float32; allow a little more for libm differences between platforms.
    assert np.max(np.abs(img - want)) < 2e-5
    assert img.max() > 0.05
