"""Images through OpenImageIO (``dse.io.images``): written atomically, read back, and the
error metrics of one image against another."""

from __future__ import annotations

import numpy as np
import pytest

from dse.errors import InputError
from dse.io.images import compare_images, error_map, read_image, write_exr, write_png


def test_images_round_trip_and_are_written_atomically(tmp_path):
    rgb = np.random.default_rng(1).random((7, 9, 3))
    write_exr(tmp_path / "a.exr", rgb)
    write_png(tmp_path / "a.png", rgb)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.exr", "a.png"]   # no temp files
    assert np.max(np.abs(read_image(tmp_path / "a.exr") - rgb)) < 1e-7       # float32
    png = read_image(tmp_path / "a.png")
    assert np.max(np.abs(png - np.floor(rgb * 255 + 0.5) / 255)) < 1e-6       # linear, 8-bit
    with pytest.raises(InputError, match="output folder does not exist"):
        write_exr(tmp_path / "nowhere" / "b.exr", rgb)


def test_image_error_metrics():
    a = np.zeros((10, 10, 3))
    same = compare_images(a, a)
    assert same.rms == 0.0 and same.psnr_db == float("inf") and same.max_error == 0.0
    b = a.copy()
    b[2, 3, 1] = 0.3
    e = compare_images(b, a)
    assert e.rms == pytest.approx(0.3 / np.sqrt(300), rel=1e-6)
    assert e.psnr_db == pytest.approx(20 * np.log10(np.sqrt(300) / 0.3), rel=1e-6)
    assert e.max_error == pytest.approx(0.3, rel=1e-6) and e.max_pixel == (3, 2)
    assert e.nan_count == 0 and e.flip_mean > 0
    c = b.copy()
    c[0, 0, 0] = np.nan
    assert compare_images(c, a).nan_count == 1
    assert np.array_equal(error_map(b, a), np.abs(b - a))
