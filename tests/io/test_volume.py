"""Reading volumes (``dse.io.volume``) through pyvista: every format, arrays, windows, and
every bad file an input error."""

from __future__ import annotations

import numpy as np
import pytest

from dse.config.base import validate
from dse.config.scene import SceneConfig
from dse.errors import InputError
from dse.io.volume import read_scene_volume, read_volume_file, resolve_volume_path
from dse.geometry.view import scene_geometry
from dse.config import load_machine


def _grid(data: np.ndarray, name="density", extra=None):
    import pyvista as pv
    g = pv.ImageData(dimensions=data.shape)
    g.point_data[name] = data.ravel(order="F")
    for k, v in (extra or {}).items():
        g.point_data[k] = v.ravel(order="F")
    return g


@pytest.fixture
def ramp():
    # 12 x 11 x 10 (VTK's NRRD reader takes a first axis of 9 or fewer samples for
    # vector components); voxel (x, y, z) holds x + 12 y + 3 z (mod 256), so the axes
    # cannot be confused.
    x, y, z = np.meshgrid(np.arange(12), np.arange(11), np.arange(10), indexing="ij")
    return ((x + 12 * y + 3 * z) % 256).astype(np.uint8)


def _save(data: np.ndarray, path):
    """Write a uint8 volume in the format of ``path``'s suffix."""
    suffix = path.name.split(".", 1)[1]
    if suffix == "nrrd":
        # A minimal NRRD: text header, blank line, raw bytes with x varying fastest.
        head = (f"NRRD0004\ntype: uint8\ndimension: 3\nsizes: {' '.join(map(str, data.shape))}"
                "\nencoding: raw\n\n")
        path.write_bytes(head.encode() + data.ravel(order="F").tobytes())
    elif suffix == "mha":
        import vtk
        w = vtk.vtkMetaImageWriter()
        w.SetFileName(str(path))
        w.SetCompression(False)
        w.SetInputData(_grid(data))
        w.Write()
    else:
        _grid(data).save(str(path))


@pytest.mark.parametrize("suffix", [".vti", ".vtk", ".nrrd", ".mha", ".nii"])
def test_volume_files_read_back_indexed_x_y_z(tmp_path, ramp, suffix):
    path = tmp_path / f"v{suffix}"
    _save(ramp, path)
    vol = read_volume_file(path, None if suffix != ".vti" else "density")
    assert vol.data.dtype == np.uint8 and vol.dims == (12, 11, 10)
    assert np.array_equal(vol.data, ramp)
    assert vol.data[3, 2, 1] == 3 + 24 + 3


def test_array_selection_and_window_mapping(tmp_path, ramp):
    f = ramp.astype(np.float32) * 0.5 - 10.0             # -10 ... 73.5
    path = tmp_path / "two.vti"
    _grid(ramp, extra={"temperature": f}).save(str(path))
    with pytest.raises(InputError, match=r"2 point arrays; choose one with volume.array"):
        read_volume_file(path)
    with pytest.raises(InputError, match=r"volume.array = 'pressure': no point array"):
        read_volume_file(path, "pressure")
    vol = read_volume_file(path, "temperature", window=(-10.0, 41.0))
    # lo -> 0, hi -> 255, linear, rounded, clipped: t = 0.5 v - 10 -> round(2.5 v).
    assert np.array_equal(vol.data, np.clip(np.floor(ramp * 2.5 + 0.5), 0, 255).astype(np.uint8))
    auto = read_volume_file(path, "temperature")             # no window: data min / max
    assert auto.window == (float(f.min()), float(f.max())) and auto.data.max() == 255
    assert auto.data.min() == 0


def test_integer_data_within_0_255_is_used_as_it_is(tmp_path, ramp):
    path = tmp_path / "i16.vti"
    _grid(ramp.astype(np.int16)).save(str(path))
    assert np.array_equal(read_volume_file(path).data, ramp)


@pytest.mark.parametrize("make, needle", [
    (lambda p: None, "volume file not found"),
    (lambda p: p.write_bytes(b"\x00\x01garbage" * 50), "volume"),
    (lambda p: p.write_text("<VTKFile type='ImageData'>"), "volume"),
])
def test_missing_and_corrupt_files_are_input_errors(tmp_path, make, needle):
    path = tmp_path / "bad.vti"
    make(path)
    with pytest.raises(InputError, match=needle) as e:
        read_volume_file(path, source="s.yaml", shown="bad.vti")
    assert "bad.vti" in str(e.value)


def test_truncated_file_is_an_input_error(tmp_path):
    path = tmp_path / "t.vti"
    _grid(np.arange(4096, dtype=np.uint8).reshape(16, 16, 16) % 251).save(str(path))
    raw = path.read_bytes()
    path.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(InputError, match="volume"):
        read_volume_file(path)


def test_2d_images_nan_values_and_non_scalar_arrays_are_refused(tmp_path):
    flat = tmp_path / "flat.vti"
    _grid(np.ones((8, 8, 1), np.uint8)).save(str(flat))
    with pytest.raises(InputError, match="a 2-D image is not a volume"):
        read_volume_file(flat)
    nan = tmp_path / "nan.vti"
    d = np.ones((4, 4, 4), np.float32)
    d[1, 2, 3] = np.nan
    _grid(d).save(str(nan))
    with pytest.raises(InputError, match="1 voxel value.s. are NaN or infinite"):
        read_volume_file(nan)
    import pyvista as pv
    vec = tmp_path / "vec.vti"
    g = pv.ImageData(dimensions=(3, 3, 3))
    g.point_data["v"] = np.ones((27, 3))
    g.save(str(vec))
    with pytest.raises(InputError, match="3 components"):
        read_volume_file(vec)
    const = tmp_path / "const.vti"
    _grid(np.full((3, 3, 3), 2.5, np.float32)).save(str(const))
    with pytest.raises(InputError, match="give volume.window"):
        read_volume_file(const)


def test_scene_paths_are_relative_to_the_scene_and_pyvista_examples_resolve(tmp_path, ramp):
    (tmp_path / "data").mkdir()
    _grid(ramp).save(str(tmp_path / "data" / "v.vti"))
    scene = validate(SceneConfig, {"camera": {"eye": [20, 0, 0], "look_at": [2, 2, 1]},
                                   "volume": {"path": "data/v.vti"}}, "s.yaml")
    assert read_scene_volume(scene, "s.yaml", tmp_path).dims == (12, 11, 10)
    frog = resolve_volume_path("pyvista-examples:frog_tissues.vti", None)
    assert frog.is_file() and frog.name == "frog_tissues.vti"
    fscene = validate(SceneConfig, {"camera": {"eye": [900, 0, 0], "look_at": [0, 0, 0]},
                                    "volume": {"path": "pyvista-examples:frog_tissues.vti"}},
                      "f.yaml")
    from vtkmodules.vtkCommonCore import vtkObject
    shown = vtkObject.GetGlobalWarningDisplay()
    try:
        assert scene_geometry(fscene, load_machine(None), "f.yaml").dims == (500, 470, 136)
    finally:
        # dse.io.volume_header turns VTK's warnings off for the whole process.
        vtkObject.SetGlobalWarningDisplay(shown)


def test_dims_only_scene_has_no_voxels_to_render():
    scene = validate(SceneConfig, {"camera": {"eye": [20, 0, 0], "look_at": [2, 2, 1]},
                                   "volume": {"dims": [4, 4, 4]}}, "s.yaml")
    with pytest.raises(InputError, match="rendering needs voxels"):
        read_scene_volume(scene, "s.yaml")
