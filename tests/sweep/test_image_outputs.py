"""Image outputs go through the renderer's entry point, once per image-affecting config."""

from __future__ import annotations

import types

from dse.sweep import images
from dse.sweep.run import run_sweep

BODY = """
axes:
  memory.cycle_ns: [50, 100, 150]
  vmu.interpolation: [discrete, continuous]
  rdp.culling: [true, false]
derived:
  screen.width: 16
  screen.height: 16
outputs: [timing, image_error]
"""


def test_points_differing_only_in_timing_share_one_rendering(tmp_path, monkeypatch, rows_as_dicts,
                                                             write_sweep):
    calls = []

    def image_metrics(cfg, scene, *, base_dir, outputs):
        calls.append((cfg.vmu.interpolation, outputs))
        return {"psnr_db": 40.0 if cfg.vmu.interpolation == "discrete" else 52.5,
                "samples": cfg.screen.width * cfg.volume.n}
    fake = types.SimpleNamespace(image_metrics=image_metrics,
                                 TIMING_ONLY_KEYS=("memory", "rdp.culling"))
    monkeypatch.setattr(images, "_renderer", lambda: fake)
    images.clear()
    s = run_sweep(write_sweep(tmp_path, BODY), tmp_path / "out", jobs=1, progress=False)
    assert (s.stored_done, s.stored_failed) == (12, 0)
    # memory cycle and culling are timing-only for this renderer: one rendering per
    # interpolation model.
    assert sorted(calls) == [("continuous", ("timing", "image_error")),
                             ("discrete", ("timing", "image_error"))]
    for row in rows_as_dicts(s.db_path):
        assert row["psnr_db"] == (40.0 if row["vmu.interpolation"] == "discrete" else 52.5)
        assert row["samples"] == 16 * 512 and row["frame_time_s"] > 0
        assert row["outputs"] == "timing,image_error"


def test_a_renderer_that_raises_fails_its_points_only(tmp_path, monkeypatch, rows_as_dicts,
                                                      write_sweep):
    def image_metrics(cfg, scene, *, base_dir, outputs):
        if cfg.vmu.interpolation == "continuous":
            raise ValueError("no volume to render in a dims-only scene")
        return {"psnr_db": 40.0}
    monkeypatch.setattr(images, "_renderer", lambda: types.SimpleNamespace(
        image_metrics=image_metrics, TIMING_ONLY_KEYS=()))
    images.clear()
    s = run_sweep(write_sweep(tmp_path, BODY), tmp_path / "out", jobs=1, progress=False)
    assert (s.stored_done, s.stored_failed) == (6, 6)
    failed = [r for r in rows_as_dicts(s.db_path) if r["status"] == "failed"]
    assert {r["vmu.interpolation"] for r in failed} == {"continuous"}
    assert all("ValueError: no volume to render" in r["error"] for r in failed)


def test_the_image_key_ignores_timing_only_keys():
    a = {"memory": {"cycle_ns": 50.0, "copies": 3}, "vmu": {"interpolation": "discrete"},
         "rdp": {"culling": True}, "fifo": {"rdp_pvm": 4}}
    b = {"memory": {"cycle_ns": 90.0, "copies": 1}, "vmu": {"interpolation": "discrete"},
         "rdp": {"culling": False}, "fifo": {"rdp_pvm": 1}}
    c = dict(b, vmu={"interpolation": "continuous"})
    keys = ("memory", "rdp.culling", "fifo")
    assert images.image_key(a, "s", keys) == images.image_key(b, "s", keys)
    assert images.image_key(a, "s", keys) != images.image_key(c, "s", keys)
    assert images.image_key(a, "s", keys) != images.image_key(a, "t", keys)
