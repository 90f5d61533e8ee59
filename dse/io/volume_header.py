"""A volume file's dimensions from its header alone: no voxel is read.

Timing questions need only the volume's size.  VTK's readers can read a
file's meta-data without its arrays (``UpdateInformation``), which gives the
whole extent for every format they know.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError

__all__ = ["volume_dims_from_header", "READERS"]

#: file suffix -> (vtk module, reader class)
READERS = {
    ".vti": ("vtkmodules.vtkIOXML", "vtkXMLImageDataReader"),
    ".vtk": ("vtkmodules.vtkIOLegacy", "vtkStructuredPointsReader"),
    ".nrrd": ("vtkmodules.vtkIOImage", "vtkNrrdReader"),
    ".nhdr": ("vtkmodules.vtkIOImage", "vtkNrrdReader"),
    ".mha": ("vtkmodules.vtkIOImage", "vtkMetaImageReader"),
    ".mhd": ("vtkmodules.vtkIOImage", "vtkMetaImageReader"),
}


def volume_dims_from_header(path: str | Path, source: str, key: str = "volume.path"):
    """(nx, ny, nz) of the volume file ``path``, read from its header by VTK's reader for
    its suffix (:data:`READERS`) without its voxels.  InputError, naming ``source`` and
    ``key``, for a missing file, an unknown suffix, an unreadable header or impossible
    dimensions."""
    import importlib

    p = Path(path)
    if not p.is_file():
        raise InputError("volume file not found", source=source, key=key, value=str(path))
    suffix = p.suffix.lower()
    if suffix not in READERS:
        raise InputError(f"cannot read the dimensions of a {suffix or 'suffix-less'} file "
                         f"without loading it; known: {', '.join(sorted(READERS))}",
                         source=source, key=key, value=str(path),
                         fix="give volume.dims for timing-only runs")
    mod, cls = READERS[suffix]
    from vtkmodules.vtkCommonCore import vtkObject
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp

    reader = getattr(importlib.import_module(mod), cls)()
    reader.SetFileName(str(p))
    # VTK prints to stderr on bad files; we report instead (and restore the setting).
    shown = vtkObject.GetGlobalWarningDisplay()
    vtkObject.GlobalWarningDisplayOff()
    try:
        reader.UpdateInformation()
    except Exception as exc:  # VTK rarely raises, but a broken file must not crash us
        raise InputError(f"cannot read the volume header: {exc}", source=source, key=key,
                         value=str(path)) from None
    finally:
        vtkObject.SetGlobalWarningDisplay(shown)
    info = reader.GetOutputInformation(0)
    extent = info.Get(sddp.WHOLE_EXTENT()) if info is not None else None
    if not extent or len(extent) != 6:
        raise InputError("not a readable image volume (no extent in its header)",
                         source=source, key=key, value=str(path))
    dims = tuple(int(extent[2 * i + 1] - extent[2 * i] + 1) for i in range(3))
    if min(dims) < 1:
        raise InputError(f"the header gives impossible dimensions {list(dims)}", source=source,
                         key=key, value=str(path))
    return dims
