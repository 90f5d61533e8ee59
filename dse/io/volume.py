"""Reading a scene's volume: a file through pyvista, or a synthetic generator.

Files: whatever ``pyvista.read`` reads as an image grid (``.vti``, ``.vtk``
structured points, ``.nrrd``/``.nhdr``, ``.mha``/``.mhd`` and others).  The point
array is ``volume.array``, or the only point array when the file has one.  Voxel
values: uint8 data, and integer data already within 0 ... 255, are used as they
are; otherwise ``volume.window: [lo, hi]`` maps lo -> 0 and hi -> 255 linearly
(rounded, clipped), and without a window the data's own [min, max] is the window.
A relative path is relative to the scene file; ``pyvista-examples:NAME`` is a
file shipped in pyvista's ``examples`` package folder.  Every problem (missing,
unreadable, corrupt or truncated file, unknown or non-scalar array, a volume with
an edge shorter than 2 voxels, NaN or infinite values) is an InputError.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..config.scene import PYVISTA_EXAMPLES_PREFIX, SceneConfig
from ..errors import InputError
from ..render.volumes import MIN_EDGE, Volume, synthetic_volume, window_to_uint8

__all__ = ["resolve_volume_path", "read_volume_file", "read_scene_volume"]

KEY = "volume.path"


def resolve_volume_path(path: str, base_dir: Path | None) -> Path:
    """The file a ``volume.path`` names: relative to ``base_dir`` (the scene file's folder)
    unless absolute, or ``pyvista-examples:NAME`` in pyvista's examples folder."""
    if path.startswith(PYVISTA_EXAMPLES_PREFIX):
        import pyvista.examples
        return Path(pyvista.examples.__file__).resolve().parent / path[len(PYVISTA_EXAMPLES_PREFIX):]
    p = Path(path)
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    return p


def _read_dataset(path: Path, source: str, shown: str):
    """The pyvista ImageData of ``path`` (``shown``: the path as the scene gives it, for
    messages), VTK's and pyvista's warnings kept quiet; InputError for a missing file, one
    pyvista cannot read, a multi-block file or a data set that is not an image grid."""
    import pyvista
    from vtkmodules.vtkCommonCore import vtkObject

    if not path.exists():
        raise InputError("volume file not found", source=source, key=KEY, value=shown)
    if not path.is_file():
        raise InputError("is not a file", source=source, key=KEY, value=shown)
    # VTK would print to stderr and pyvista warn: we report instead.  Both settings are
    # process-wide, so they are restored afterwards.
    shown_before = vtkObject.GetGlobalWarningDisplay()
    vtkObject.GlobalWarningDisplayOff()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mesh = pyvista.read(str(path))
            if isinstance(mesh, pyvista.ImageData):
                mesh.point_data.keys()         # arrays are read lazily by some readers
    except Exception as exc:  # pyvista/VTK raise many types on bad files
        msg = " ".join(str(exc).split())[:160] or type(exc).__name__
        raise InputError(f"cannot read the volume file: {msg}", source=source, key=KEY,
                         value=shown) from None
    finally:
        vtkObject.SetGlobalWarningDisplay(shown_before)
    if isinstance(mesh, pyvista.MultiBlock):
        raise InputError("holds several data sets (a multi-block file), not one image volume",
                         source=source, key=KEY, value=shown)
    if not isinstance(mesh, pyvista.ImageData):
        raise InputError(f"is a {type(mesh).__name__}, not an image volume (a regular grid "
                         "such as .vti, .nrrd, .mha or legacy .vtk structured points)",
                         source=source, key=KEY, value=shown)
    return mesh


def _pick_array(mesh, name: str | None, source: str, shown: str,
                kind: str = "point") -> np.ndarray:
    """The point array ``name`` of ``mesh`` (the only one when ``name`` is None) as a flat
    array; InputError when there is none, several and no name, an unknown name, or a
    vector array.  ``kind``: what the file's arrays are called in messages."""
    names = list(mesh.point_data.keys())
    if name is None:
        if len(names) == 1:
            name = names[0]
        elif not names:
            cells = list(mesh.cell_data.keys())
            extra = f" (it has cell arrays {cells}, which are not voxel values)" if cells else ""
            raise InputError(f"the file has no point-data array{extra}; the file may be "
                             "truncated or empty", source=source, key=KEY, value=shown)
        else:
            raise InputError(f"the file has {len(names)} {kind} arrays; choose one with "
                             f"volume.array: one of {names}", source=source, key="volume.array")
    elif name not in names:
        raise InputError(f"no point array of that name in {shown}; the file has {names}",
                         source=source, key="volume.array", value=name)
    arr = np.asarray(mesh.point_data[name])
    if arr.ndim != 1:
        raise InputError(f"array {name!r} has {arr.shape[1]} components; a volume needs one "
                         "scalar per voxel", source=source, key="volume.array", value=name)
    return arr


def _to_voxels(arr: np.ndarray, window, source: str, shown: str):
    """(uint8 voxels, the window used or None): ``arr`` as it is when uint8 or integers in
    0 ... 255, else mapped by ``window`` or the data's own range; InputError for values
    that are not real numbers, NaN or infinite values, or a constant float array."""
    if not np.issubdtype(arr.dtype, np.number) or np.issubdtype(arr.dtype, np.complexfloating):
        raise InputError(f"the voxel array has type {arr.dtype}, not real numbers",
                         source=source, key=KEY, value=shown)
    if np.issubdtype(arr.dtype, np.floating):
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        if bad:
            raise InputError(f"{bad} voxel value(s) are NaN or infinite", source=source,
                             key=KEY, value=shown, fix="repair the file or mask the values")
    if window is not None:
        return window_to_uint8(arr, window), (float(window[0]), float(window[1]))
    if arr.dtype == np.uint8:
        return arr, None
    lo, hi = (arr.min(), arr.max()) if arr.size else (0, 0)
    if np.issubdtype(arr.dtype, np.integer) and lo >= 0 and hi <= 255:
        return arr.astype(np.uint8), None
    if not hi > lo:
        raise InputError(f"every voxel has the value {lo}: there is no range to map to "
                         "0 ... 255", source=source, key=KEY, value=shown,
                         fix="give volume.window: [lo, hi]")
    return window_to_uint8(arr, (lo, hi)), (float(lo), float(hi))


_NRRD_BYTES = {"uint8": 1, "uchar": 1, "unsigned char": 1, "int8": 1, "signed char": 1,
               "int16": 2, "short": 2, "uint16": 2, "ushort": 2, "unsigned short": 2,
               "int32": 4, "int": 4, "uint32": 4, "uint": 4, "unsigned int": 4, "float": 4,
               "int64": 8, "uint64": 8, "double": 8}


def _check_nrrd_payload(path: Path, source: str, shown: str) -> None:
    """A raw, attached NRRD whose data is shorter than its header's sizes is truncated.

    VTK's reader pads such a file silently, so the header is checked against the file size.
    """
    try:
        with open(path, "rb") as fh:
            head = fh.read(65536)
    except OSError:
        return
    end = head.find(b"\n\n")
    if not head.startswith(b"NRRD") or end < 0:
        return
    fields = {}
    for line in head[:end].decode("latin-1").splitlines()[1:]:
        if ":" in line and not line.startswith("#"):
            k, v = line.split(":", 1)
            fields[k.strip().lower()] = v.strip().lower()
    if fields.get("encoding") != "raw" or "data file" in fields or "datafile" in fields:
        return
    try:
        sizes = [int(x) for x in fields["sizes"].split()]
        need = int(np.prod(sizes, dtype=object)) * _NRRD_BYTES[fields["type"]]
    except (KeyError, ValueError):
        return
    have = path.stat().st_size - (end + 2)
    if have < need:
        raise InputError(f"the header gives sizes {sizes} ({need:,} bytes of data) but the file "
                         f"holds {have:,}: it is truncated or its header is wrong",
                         source=source, key=KEY, value=shown)


def read_volume_file(path: Path, array: str | None = None, window=None,
                     source: str = "(scene)", shown: str | None = None) -> Volume:
    """Read the volume file ``path`` into a ``Volume`` of uint8 voxels indexed [x, y, z]:
    point array ``array`` (the only one when None), mapped to 0 ... 255 by ``window`` when
    needed (the module docstring); a file of cell values becomes point values (the mean of
    the cells around each point) with a note in ``info``.  ``source`` and ``shown`` name
    the scene and the path in messages.  Every problem is an InputError."""
    shown = shown if shown is not None else str(path)
    mesh = _read_dataset(Path(path), source, shown)
    if Path(path).suffix.lower() == ".nrrd":
        _check_nrrd_payload(Path(path), source, shown)
    dims = tuple(int(d) for d in mesh.dimensions)
    if min(dims) < 1 or mesh.n_points == 0:
        raise InputError("cannot read the volume file: it holds no voxels (empty, truncated "
                         "or corrupt)", source=source, key=KEY, value=shown)
    if min(dims) < MIN_EDGE:
        raise InputError(f"is {dims[0]}x{dims[1]}x{dims[2]} points: a volume needs at least "
                         f"{MIN_EDGE} voxels along every axis (a 2-D image is not a volume)",
                         source=source, key=KEY, value=shown)
    note = None
    cells = list(mesh.cell_data.keys())
    points = list(mesh.point_data.keys())
    if cells and (not points if array is None else array in cells and array not in points):
        # Values per cell (between the grid points): the renderer samples point values, so
        # each point takes the mean of the cells around it (pyvista/VTK's
        # cell_data_to_point_data); the volume keeps the grid's point dimensions.
        dtypes = {k: np.asarray(mesh.cell_data[k]).dtype for k in cells}
        mesh = mesh.cell_data_to_point_data()
        note = (f"{shown} holds cell data ({', '.join(cells)}) and no point data: rendered "
                "from point values interpolated from the cells (each point the mean of the "
                "cells that touch it, VTK's cell_data_to_point_data)")
    arr = _pick_array(mesh, array, source, shown, "cell" if note else "point")
    if note:
        orig = dtypes[array if array is not None else cells[0]]
        if np.issubdtype(orig, np.integer):     # means of integers, rounded back
            arr = np.floor(np.asarray(arr, np.float64) + 0.5).astype(orig)
    if arr.shape[0] != dims[0] * dims[1] * dims[2]:
        raise InputError(f"the array has {arr.shape[0]} values for {dims[0]}x{dims[1]}x"
                         f"{dims[2]} points: the file is truncated or corrupt",
                         source=source, key=KEY, value=shown)
    vox, used = _to_voxels(arr, window, source, shown)
    # VTK stores x fastest: flat index x + nx (y + ny z).
    data = np.ascontiguousarray(vox.reshape(dims[::-1]).transpose(2, 1, 0))
    return Volume(data=data, name=Path(path).stem, source=shown,
                  spacing=tuple(float(s) for s in mesh.spacing), window=used,
                  info={"array": array, "file_dims": list(dims),
                        **({"note": note, "cell_data": cells} if note else {})})


def read_scene_volume(scene: SceneConfig, source: str = "(scene)",
                      base_dir: Path | None = None) -> Volume:
    """The voxels of ``scene``'s ``volume`` section as a ``Volume``: a synthetic
    generator's, or the file's (``base_dir``: where a relative path is read from), checked
    against ``volume.dims`` when given.  ``source`` names the scene in messages;
    InputError for a section with dims only, or any problem with the file."""
    vol = scene.volume
    if vol.synthetic is not None:
        return synthetic_volume(vol, source)
    if vol.path is None:
        raise InputError("gives only dims: rendering needs voxels, from volume.path or "
                         "volume.synthetic", source=source, key="volume.dims",
                         value=list(vol.dims) if vol.dims else None)
    path = resolve_volume_path(vol.path, base_dir)
    volume = read_volume_file(path, vol.array, vol.window, source, shown=vol.path)
    if vol.dims is not None and tuple(vol.dims) != volume.dims:
        raise InputError(f"the file holds {volume.dims[0]}x{volume.dims[1]}x{volume.dims[2]} "
                         "voxels, not the volume.dims given", source=source, key="volume.dims",
                         value=list(vol.dims))
    return volume
