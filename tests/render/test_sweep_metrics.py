"""The renderer's sweep entry point (``dse.render.image_metrics``)."""

from __future__ import annotations

import pytest

import dse.render
from dse.config import load_machine, load_scene
from dse.errors import InputError
from dse.sweep.images import image_key


def test_image_metrics_of_a_scene_with_its_error(scenes_dir):
    cfg = load_machine(None, [("screen.width", 24), ("screen.height", 20), ("volume.n", 64)])
    scene = load_scene(scenes_dir / "sphere.yaml")
    m = dse.render.image_metrics(cfg, scene, base_dir=scenes_dir,
                                 outputs=("image", "image_error"))
    assert m["rays_dispatched"] > 0 and m["samples"] > 0 and 0 < m["image_mean"] < m["image_max"]
    assert 20 < m["psnr_db"] < 90 and m["rms"] > 0 and m["nan_count"] == 0
    assert "wall_s" not in m                      # the sweep drops a bare wall_s
    only = dse.render.image_metrics(cfg, scene, base_dir=scenes_dir, outputs=("image",))
    assert "psnr_db" not in only and only["image_mean"] == m["image_mean"]


def test_standard_view_has_nothing_to_render():
    with pytest.raises(InputError, match="no voxels to render"):
        dse.render.image_metrics(load_machine(None), None, base_dir=None, outputs=("image",))


def test_timing_only_keys_leave_culling_in_the_image_key():
    keys = dse.render.TIMING_ONLY_KEYS
    a = {"memory": {"cycle_ns": 50.0}, "vmu": {"interpolation": "discrete", "nodes": 4},
         "rdp": {"culling": True}}
    b = {"memory": {"cycle_ns": 90.0}, "vmu": {"interpolation": "discrete", "nodes": 4},
         "rdp": {"culling": True}}
    c = dict(b, rdp={"culling": False})
    assert image_key(a, "s", keys) == image_key(b, "s", keys)
    assert image_key(b, "s", keys) != image_key(c, "s", keys)
    # A folded VMU composites pass by pass, which fixed point can see.
    d = dict(b, vmu={"interpolation": "discrete", "nodes": 8})
    assert image_key(b, "s", keys) != image_key(d, "s", keys)
