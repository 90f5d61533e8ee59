"""Hostile volume files (truncated, wrong type, NaN voxels, wrong dimensions, a 2-D image)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["hostile_volume_files"]


def _grid(data, name="density"):
    """A pyvista ImageData of ``data``'s shape with ``data`` as point array ``name``."""
    import pyvista as pv
    g = pv.ImageData(dimensions=data.shape)
    g.point_data[name] = data.ravel(order="F")
    return g


def _nrrd(path: Path, sizes: str, kind: str, payload: bytes) -> None:
    """Write a raw NRRD file: a header with ``sizes`` and ``kind``, then ``payload``."""
    head = f"NRRD0004\ntype: {kind}\ndimension: 3\nsizes: {sizes}\nencoding: raw\n\n"
    path.write_bytes(head.encode() + payload)


def hostile_volume_files(folder: Path) -> list[str]:
    """Write the hostile files into ``folder``; their names (plus one that does not exist):
    a truncated and an empty VTI, garbage, a short and a wrongly typed NRRD, NaN and
    infinite voxels, a 2-D image, a file with two arrays, and a folder named like a
    volume.  Every one must be refused cleanly by whatever reads it."""
    ramp = (np.arange(6 * 5 * 4) % 256).astype(np.uint8).reshape(6, 5, 4)
    _grid(ramp).save(str(folder / "ok.vti"))
    full = (folder / "ok.vti").read_bytes()
    (folder / "truncated.vti").write_bytes(full[: len(full) // 2])
    (folder / "empty.vti").write_bytes(b"")
    (folder / "garbage.nrrd").write_bytes(bytes(range(256)) * 8)
    _nrrd(folder / "short.nrrd", "10 10 10", "uint8", bytes(500))
    _nrrd(folder / "wrongtype.nrrd", "6 5 4", "double", bytes(120))
    nan = ramp.astype(np.float32)
    nan[1, 2, 3] = np.nan
    _grid(nan).save(str(folder / "nan.vti"))
    inf = ramp.astype(np.float64)
    inf[0, 0, 0] = -np.inf
    _grid(inf).save(str(folder / "inf.vti"))
    _grid(ramp[:, :, :1].copy()).save(str(folder / "image2d.vti"))
    two = _grid(ramp)
    two.point_data["v"] = np.zeros((ramp.size, 3))
    two.save(str(folder / "twoarrays.vti"))
    (folder / "folder.vti").mkdir(exist_ok=True)
    return ["truncated.vti", "empty.vti", "garbage.nrrd", "short.nrrd", "wrongtype.nrrd",
            "nan.vti", "inf.vti", "image2d.vti", "twoarrays.vti", "folder.vti", "missing.vti"]
