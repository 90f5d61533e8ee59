"""Fixtures of the renderer's tests: running ``dse render`` and writing small scenes."""

from __future__ import annotations

import functools

import pytest

#: A small screen and machine for the command's runs (the shipped scenes are 64^3 or less).
SMALL = ("--set", "screen.width=48", "--set", "screen.height=40", "--set", "volume.n=64")


@pytest.fixture
def dse_render(run_dse, models_dir):
    """``dse_render(*args)``: ``dse render models/akashi92.yaml ARGS`` by ``run_dse``;
    returns (exit status, stdout, stderr)."""
    return functools.partial(run_dse, "render", models_dir / "akashi92.yaml")


@pytest.fixture
def small_render_args():
    """The --set arguments of a 48 x 40 screen on a machine of volume.n = 64."""
    return list(SMALL)


@pytest.fixture
def write_scene(tmp_path):
    """``write_scene(volume, transfer=None)``: tmp_path/scene.yaml with an oblique camera
    on a 16^3 volume and the given ``volume`` (and ``transfer``) sections; returns its path."""
    import yaml

    def write(volume: dict, transfer: dict | None = None):
        data = {"camera": {"eye": [60, -40, 30], "look_at": [7.5, 7.5, 7.5]},
                "volume": volume}
        if transfer:
            data["transfer"] = transfer
        p = tmp_path / "scene.yaml"
        p.write_text(yaml.safe_dump(data))
        return p
    return write


@pytest.fixture(scope="session")
def small_scene():
    """``small_scene(**sections)``: a validated SceneConfig of an 8^3 volume (dims only)
    seen from (40, -30, 20), with the given sections (``transfer=``, ``masks=``, ...)."""
    from dse.config.base import validate
    from dse.config.scene import SceneConfig

    def make(**sections):
        return validate(SceneConfig, {"camera": {"eye": [40, -30, 20], "look_at": [7, 7, 7]},
                                      "volume": {"dims": [8, 8, 8]}, **sections}, "s.yaml")
    return make
