"""The machine emulator against the test vector of an independent implementation."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dse.config import load_machine, load_scene
from dse.io.images import read_image
from dse.io.volume import read_scene_volume
from dse.render.emulator import render_machine

VECTORS = Path(__file__).resolve().parents[1] / "data" / "vectors"


def _expected():
    return json.loads((VECTORS / "vector1-expected.json").read_text())


def _machine(exp):
    w, h = exp["screen"]
    s = exp["settings"]
    return load_machine(None, [("volume.n", exp["volume_n"]), ("screen.width", w),
                               ("screen.height", h), *s.items()])


def test_vector1_discrete_machine_image_matches_to_float_rounding():
    exp = _expected()
    scene = load_scene(VECTORS / "vector1.yaml")
    vol = read_scene_volume(scene, "vector1.yaml", VECTORS)
    img = render_machine(_machine(exp), scene, vol)
    ref = read_image(VECTORS / exp["image"])
    assert img.rays_dispatched == exp["rays_meeting_volume"]
    assert img.rgb.shape == ref.shape
    # The expected image is float32: agreement to its rounding, nothing more.
    assert np.max(np.abs(img.rgb - ref)) < 1e-6
    assert np.count_nonzero(ref) > 1000          # the vector is not a blank image


def test_vector1_through_the_command_line(tmp_path, dse_render):
    exp = _expected()
    w, h = exp["screen"]
    out = tmp_path / "v1.exr"
    argv = ["--scene", VECTORS / "vector1.yaml", "-o", out, "--json",
            "--set", f"volume.n={exp['volume_n']}", "--set", f"screen.width={w}",
            "--set", f"screen.height={h}"]
    for k, v in exp["settings"].items():
        argv += ["--set", f"{k}={json.dumps(v) if isinstance(v, bool) else v}"]
    code, stdout, err = dse_render(*argv)
    assert code == 0, err
    report = json.loads(stdout)
    assert report["rays_dispatched"] == exp["rays_meeting_volume"]
    assert np.max(np.abs(read_image(out) - read_image(VECTORS / exp["image"]))) < 1e-6


@pytest.mark.parametrize("composite", ["tree", "sequential"])
def test_vector1_in_both_compositing_orders(composite):
    exp = _expected()
    scene = load_scene(VECTORS / "vector1.yaml")
    vol = read_scene_volume(scene, "vector1.yaml", VECTORS)
    img = render_machine(_machine(exp), scene, vol, composite=composite)
    assert np.max(np.abs(img.rgb - read_image(VECTORS / exp["image"]))) < 1e-6
