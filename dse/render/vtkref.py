"""VTK renderings of a scene: the GPU ray caster (to validate the reference) and the
fixed-point CPU ray caster (the speed benchmark's opponent).

Settings that make VTK comparable (found by trying VTK 9 and pyvista): unit voxel spacing with the
first voxel at the origin, colour and opacity functions set on the volume property
directly (linear RGB, opacity unit distance 1, trilinear or nearest, no shading),
composite blending, a fixed sample distance, one ray per pixel, no jittering, the
camera given explicitly, black background, RGB read back from the 8-bit frame buffer.
Off-screen rendering goes through EGL when there is no X display.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

from .transfer import TransferTables

__all__ = ["VtkVolumeRender", "render_vtk"]


def _vtk():
    """The vtk module with its volume and OpenGL back ends registered (EGL off screen when
    there is no X display)."""
    if not os.environ.get("DISPLAY"):
        # Without this VTK first tries X and prints a warning before falling back to EGL.
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (registers the mappers)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (registers the OpenGL back end)
    import vtk
    return vtk


def _image_data(vtk, data: np.ndarray):
    """``data`` ([x, y, z] uint8) as vtkImageData with unit spacing from the origin."""
    from vtkmodules.util import numpy_support
    img = vtk.vtkImageData()
    img.SetDimensions(*data.shape)
    img.SetSpacing(1.0, 1.0, 1.0)
    img.SetOrigin(0.0, 0.0, 0.0)
    flat = np.ascontiguousarray(data.ravel(order="F"))     # VTK stores x fastest
    arr = numpy_support.numpy_to_vtk(flat, deep=True, array_type=vtk.VTK_UNSIGNED_CHAR)
    arr.SetName("voxels")
    img.GetPointData().SetScalars(arr)
    return img


def _property(vtk, tables: TransferTables, linear: bool):
    """(volume property, colour function, opacity function) of the transfer function's
    control points: opacity per unit distance, no shading, trilinear or nearest."""
    ctf = vtk.vtkColorTransferFunction()
    for v, r, g, b in tables.color_points:
        ctf.AddRGBPoint(float(v), float(r), float(g), float(b))
    otf = vtk.vtkPiecewiseFunction()
    for v, o in tables.opacity_points:
        otf.AddPoint(float(v), float(o))
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetScalarOpacityUnitDistance(1.0)
    prop.ShadeOff()
    if linear:
        prop.SetInterpolationTypeToLinear()
    else:
        prop.SetInterpolationTypeToNearest()
    return prop, ctf, otf


class VtkVolumeRender:
    """A VTK scene (volume, transfer function, camera) that can be rendered repeatedly.

    mapper: ``"gpu"`` (vtkOpenGLGPUVolumeRayCastMapper) or ``"fixed"``
    (vtkFixedPointVolumeRayCastMapper).
    """

    def __init__(self, data: np.ndarray, tables: TransferTables, camera, width: int,
                 height: int, mapper: str = "gpu", sample_distance: float = 1.0,
                 linear: bool = True) -> None:
        vtk = _vtk()
        self.vtk = vtk
        self.width, self.height = int(width), int(height)
        self.image = _image_data(vtk, data)
        self.prop, self._ctf, self._otf = _property(vtk, tables, linear)
        if mapper == "gpu":
            m = vtk.vtkOpenGLGPUVolumeRayCastMapper()
            m.SetBlendModeToComposite()
            m.SetSampleDistance(float(sample_distance))
            m.AutoAdjustSampleDistancesOff()
            m.LockSampleDistanceToInputSpacingOff()
            m.SetImageSampleDistance(1.0)
            m.UseJitteringOff()
        elif mapper == "fixed":
            m = vtk.vtkFixedPointVolumeRayCastMapper()
            m.SetBlendModeToComposite()
            m.SetSampleDistance(float(sample_distance))
            m.AutoAdjustSampleDistancesOff()
            m.SetImageSampleDistance(1.0)
            m.LockSampleDistanceToInputSpacingOff()
            m.IntermixIntersectingGeometryOff()
        else:
            raise ValueError(f"unknown VTK mapper {mapper!r}")
        m.SetInputData(self.image)
        self.mapper = m
        vol = vtk.vtkVolume()
        vol.SetMapper(m)
        vol.SetProperty(self.prop)
        self.ren = vtk.vtkRenderer()
        self.ren.SetBackground(0.0, 0.0, 0.0)
        self.ren.AddVolume(vol)
        self.win = vtk.vtkRenderWindow()
        self.win.SetOffScreenRendering(1)
        self.win.SetMultiSamples(0)
        self.win.SetSize(self.width, self.height)
        self.win.AddRenderer(self.ren)
        self.set_camera(camera, data.shape)

    def set_camera(self, camera, dims) -> None:
        """Give VTK the project's camera (eye, direction, up, vertical field of view)."""
        c = self.ren.GetActiveCamera()
        centre = (np.asarray(dims, dtype=np.float64) - 1.0) / 2.0
        dist = max(float(np.dot(centre - camera.eye, camera.f)), 1.0)
        c.SetPosition(*camera.eye)
        c.SetFocalPoint(*(camera.eye + dist * camera.f))
        c.SetViewUp(*camera.u)
        if camera.parallel:
            c.ParallelProjectionOn()
            c.SetParallelScale(camera.parallel_scale)
        else:
            c.ParallelProjectionOff()
            c.SetViewAngle(math.degrees(2.0 * math.atan(camera.tan_half_fov)))
        self.ren.ResetCameraClippingRange()
        near, far = c.GetClippingRange()
        c.SetClippingRange(max(1e-3, near * 0.5), far * 2.0)

    def render(self) -> float:
        """Render one frame; returns its wall time in seconds."""
        self.mapper.Modified()
        t0 = time.perf_counter()
        self.win.Render()
        return time.perf_counter() - t0

    def rgb(self) -> np.ndarray:
        """The frame buffer as float64 linear RGB in [0, 1], row 0 at the top."""
        from vtkmodules.util import numpy_support
        w2i = self.vtk.vtkWindowToImageFilter()
        w2i.SetInput(self.win)
        w2i.SetInputBufferTypeToRGB()
        w2i.ReadFrontBufferOff()
        w2i.Update()
        out = w2i.GetOutput()
        arr = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars())
        img = arr.reshape(self.height, self.width, -1)[::-1, :, :3]
        return img.astype(np.float64) / 255.0

    def close(self) -> None:
        """Release the render window (and its GL context)."""
        self.win.Finalize()


def render_vtk(data: np.ndarray, tables: TransferTables, camera, width: int, height: int,
               mapper: str = "gpu", sample_distance: float = 1.0,
               linear: bool = True) -> np.ndarray:
    """One VTK frame of ``data`` ([x, y, z] uint8) with ``tables``' transfer function
    through ``camera`` on a ``width`` x ``height`` screen, as float64 linear RGB
    (height, width, 3) from the 8-bit frame buffer (``mapper``, ``sample_distance``,
    ``linear``: as :class:`VtkVolumeRender`)."""
    r = VtkVolumeRender(data, tables, camera, width, height, mapper, sample_distance, linear)
    try:
        r.render()
        return r.rgb()
    finally:
        r.close()
