"""``dse render`` outputs: format from the extension, both images and a readable error map
with --compare, cell-data volumes, and what --help says about --scene."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dse.cli import build_parser
from dse.io.images import BAR_PX, read_image
from dse.io.volume import read_volume_file


@pytest.fixture
def render_sphere(dse_render, scenes_dir, small_render_args):
    """``render_sphere(out)``: the sphere scene rendered with --compare --json into ``out``;
    the JSON report."""
    def run(out):
        code, stdout, err = dse_render("--scene", scenes_dir / "sphere.yaml", "-o", out,
                                       "--compare", "--json", *small_render_args)
        assert code == 0, err
        return json.loads(stdout)
    return run


def test_png_and_tiff_by_extension_with_both_images_and_a_scaled_error_map(tmp_path,
                                                                           render_sphere):
    from matplotlib import colormaps
    exr = render_sphere(tmp_path / "s.exr")
    machine, ref = read_image(tmp_path / "s.exr"), read_image(exr["reference_image"])
    # the scale is the largest error of any channel of any pixel
    assert exr["error_scale"] == pytest.approx(float(np.abs(machine - ref).max()), rel=1e-6)
    png = render_sphere(tmp_path / "s.png")
    assert png["reference_image"] == str(tmp_path / "s-reference.png")
    img, rref = read_image(tmp_path / "s.png"), read_image(tmp_path / "s-reference.png")
    assert img.shape == rref.shape == (40, 48, 3)
    assert np.abs(img - machine).max() <= 0.5 / 255 + 1e-6      # the EXR's values, 8-bit
    assert np.abs(rref - ref).max() <= 0.5 / 255 + 1e-6
    err = read_image(png["error_image"])
    assert err.shape == (40, 48 + 2 + BAR_PX, 3)                # map, gap, colour bar
    top = np.round(np.array(colormaps["magma"](1.0)[:3]) * 255) / 255
    bottom = np.round(np.array(colormaps["magma"](0.0)[:3]) * 255) / 255
    assert np.allclose(err[0, -1], top, atol=1 / 255) and np.allclose(err[-1, -1], bottom,
                                                                       atol=1 / 255)
    # scaled to its maximum: the worst pixel is the top of the bar, not nearly black
    assert np.all(np.abs(err[:, :48] - top) <= 1 / 255, axis=-1).any()
    tif = render_sphere(tmp_path / "s.tif")
    assert tif["machine_wall_s"] > 0
    t = read_image(tmp_path / "s.tif")
    assert np.abs(t - machine).max() <= 0.5 / 65535 + 1e-6       # 16-bit
    assert (tmp_path / "s-reference.tif").is_file() and (tmp_path / "s-error.tif").is_file()


def test_the_text_output_says_the_error_map_scale(tmp_path, dse_render, scenes_dir,
                                                  small_render_args):
    code, out, err = dse_render("--scene", scenes_dir / "sphere.yaml", "-o", tmp_path / "s.png",
                                "--compare", *small_render_args)
    assert code == 0
    assert "reference image -> " in out and "scaled to its maximum" in out
    assert "colour bar on the right edge" in out


def test_help_says_that_render_needs_a_scene():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    text = sub.choices["render"].format_help()
    assert "required: the standard view has a volume size but no voxels" in " ".join(
        text.split())


def _cell_vti(path, values, dims):
    """An image whose values are per cell (dims are the points: one more than the cells)."""
    import pyvista as pv
    g = pv.ImageData(dimensions=dims)
    g.cell_data["channel"] = np.asarray(values, np.uint8)
    g.save(str(path))
    return path


def test_cell_data_becomes_point_data_by_the_mean_of_the_cells(tmp_path):
    # 2 x 1 x 1 cells (3 x 2 x 2 points), values 0 and 100: the points on the shared face
    # touch both cells (mean 50), the others one cell each.
    vol = read_volume_file(_cell_vti(tmp_path / "c.vti", [0, 100], (3, 2, 2)))
    assert vol.dims == (3, 2, 2)
    assert vol.data[0].tolist() == [[0, 0], [0, 0]]
    assert vol.data[1].tolist() == [[50, 50], [50, 50]]
    assert vol.data[2].tolist() == [[100, 100], [100, 100]]
    assert "holds cell data (channel) and no point data" in vol.info["note"]


def test_a_cell_data_volume_renders_with_a_note(tmp_path, dse_render, small_render_args):
    import yaml
    rng = np.random.default_rng(0)
    _cell_vti(tmp_path / "channels.vti", rng.integers(0, 256, 15 ** 3), (16, 16, 16))
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({
        "camera": {"eye": [60, -40, 30], "look_at": [7.5, 7.5, 7.5]},
        "volume": {"path": "channels.vti"},
        "transfer": {"opacity": [[0, 0.0], [255, 0.5]]}}))
    code, out, err = dse_render("--scene", scene, "-o", tmp_path / "c.exr", *small_render_args)
    assert code == 0, err
    assert err.startswith("note: channels.vti holds cell data (channel)")
    assert read_image(tmp_path / "c.exr").max() > 0.05
