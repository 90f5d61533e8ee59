"""``dse render``: images, the JSON report, and every bad input giving exit status 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dse.io.images import BAR_PX, read_image


def test_render_compare_writes_images_and_reports_the_error(tmp_path, dse_render, scenes_dir,
                                                            small_render_args):
    out = tmp_path / "s.exr"
    code, stdout, err = dse_render("--scene", scenes_dir / "sphere.yaml", "-o", out,
                                   "--png", tmp_path / "s.png", "--z", tmp_path / "z.exr",
                                   "--compare", "--json", *small_render_args)
    assert code == 0, err
    r = json.loads(stdout)
    for key in ("psnr_db", "rms", "max_error", "samples", "rays_dispatched", "wall_s",
                "samples_per_s", "nan_count", "flip_mean", "error_image", "reference_image"):
        assert key in r, key
    assert 20 < r["psnr_db"] < 80 and r["rms"] > 0 and r["nan_count"] == 0
    assert r["rays_dispatched"] > 0 and r["samples"] > r["rays_dispatched"]
    machine, ref = read_image(out), read_image(r["reference_image"])
    assert machine.shape == (40, 48, 3) and machine.max() > 0.1
    assert np.allclose(read_image(r["error_image"]), np.abs(machine - ref), atol=1e-6)
    assert read_image(tmp_path / "s.png").shape == (40, 48, 3)
    # the error PNG is scaled to its maximum, with a colour bar beside it
    assert read_image(r["error_png"]).shape == (40, 48 + 2 + BAR_PX, 3)
    z = read_image(tmp_path / "z.exr")[..., 0]
    assert np.all(z[machine.sum(axis=-1) == 0] == 0) and z.max() > 100   # 0 where no sample


def test_reference_renderer_and_text_summary(tmp_path, dse_render, scenes_dir,
                                             small_render_args):
    code, stdout, err = dse_render("--scene", scenes_dir / "blobs.yaml", "-o",
                                   tmp_path / "b.exr", "--renderer", "reference",
                                   *small_render_args[:4], "--set", "volume.n=128")
    assert code == 0, err
    assert stdout.startswith("reference image of 'blobs'") and "samples/s" in stdout


def test_literal_formula_and_fixed_point_through_set(tmp_path, dse_render, scenes_dir,
                                                     small_render_args):
    # The sphere's opacity rises with the voxel value, so the literal formula's smaller
    # values (its weights sum to 1 - 2xy) must give a dimmer image.
    base = ["--scene", scenes_dir / "sphere.yaml", "--json", *small_render_args]
    code, a, _ = dse_render(*base, "-o", tmp_path / "a.exr")
    code2, b, _ = dse_render(*base, "-o", tmp_path / "b.exr", "--set",
                       "vmu.interpolation=bilinear_literal", "--set", "lut.output_bits=8",
                       "--set", "vcp.datapath_bits=8", "--set", "lut.delta_d_levels=4")
    assert code == code2 == 0
    assert json.loads(b)["compositing"].startswith("tree")
    assert read_image(tmp_path / "b.exr").mean() < read_image(tmp_path / "a.exr").mean()


def _vti(tmp_path, name="v.vti", shape=(16, 16, 16), arrays=("density",)):
    import pyvista as pv
    g = pv.ImageData(dimensions=shape)
    for a in arrays:
        g.point_data[a] = np.zeros(int(np.prod(shape)), np.uint8)
    g.save(str(tmp_path / name))
    return tmp_path / name


@pytest.mark.parametrize("case, needle", [
    ("missing_scene", "nope.yaml: file not found"),
    ("missing_volume", "volume.path = 'gone.vti': volume file not found"),
    ("corrupt_volume", "volume.path = 'v.vti': cannot read the volume file"),
    ("unknown_array", "volume.array = 'temp': no point array of that name"),
    ("two_arrays", "choose one with volume.array"),
    ("too_big", "larger than the machine's volume memory (volume.n = 8)"),
    ("order", "transfer.opacity[1] = [5.0, 0.1]: control points must be in strictly "
              "increasing order"),
    ("range", "transfer.color[1] = [300.0, 1.0, 1.0, 1.0]: the voxel value must be in 0 ... 255"),
    ("opacity_range", "colour and opacity values must be in 0 ... 1"),
    ("dims_only", "rendering needs voxels"),
    ("no_scene", "--scene: is required"),
    ("bad_suffix", "-o = 'out.jpg': must end in .exr or .png or .tif or .tiff"),
    ("no_folder", "the output folder does not exist"),
    ("bad_generator", "volume.params.radius = -1: must be > 0"),
    ("bad_levels", "lut.delta_d_levels = 'some': must be an integer in 1 ... 4096 or \"exact\""),
])
def test_bad_input_exits_2_with_one_clear_line(tmp_path, dse_render, write_scene, monkeypatch,
                                               case, needle):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out.exr"
    extra = []
    if case == "missing_scene":
        scene = tmp_path / "nope.yaml"
    elif case == "missing_volume":
        scene = write_scene({"path": "gone.vti"})
    elif case == "corrupt_volume":
        (tmp_path / "v.vti").write_bytes(b"<?xml version='1.0'?><VTKFile type=" + b"\x00" * 64)
        scene = write_scene({"path": "v.vti"})
    elif case == "unknown_array":
        _vti(tmp_path)
        scene = write_scene({"path": "v.vti", "array": "temp"})
    elif case == "two_arrays":
        _vti(tmp_path, arrays=("a", "b"))
        scene = write_scene({"path": "v.vti"})
    elif case == "too_big":
        _vti(tmp_path)
        scene = write_scene({"path": "v.vti"})
        extra = ["--set", "volume.n=8"]
    elif case == "order":
        scene = write_scene({"synthetic": "sphere", "size": 16},
                            {"opacity": [[10, 0.0], [5, 0.1]]})
    elif case == "range":
        scene = write_scene({"synthetic": "sphere", "size": 16},
                            {"color": [[0, 0, 0, 0], [300, 1, 1, 1]]})
    elif case == "opacity_range":
        scene = write_scene({"synthetic": "sphere", "size": 16},
                            {"opacity": [[0, 0.0], [200, 1.5]]})
    elif case == "dims_only":
        scene = write_scene({"dims": [16, 16, 16]})
    elif case == "bad_generator":
        scene = write_scene({"synthetic": "sphere", "size": 16,
                                       "params": {"radius": -1}})
    elif case == "bad_levels":
        scene = write_scene({"synthetic": "sphere", "size": 16})
        extra = ["--set", "lut.delta_d_levels=some"]
    else:
        scene = write_scene({"synthetic": "sphere", "size": 16})
    argv = ["-o", out]
    if case != "no_scene":
        argv += ["--scene", scene]
    if case == "bad_suffix":
        argv[1] = "out.jpg"
    if case == "no_folder":
        argv[1] = tmp_path / "missing" / "out.exr"
    code, stdout, err = dse_render(*argv, *extra)
    assert code == 2
    assert needle in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.suffix == ".exr"]
