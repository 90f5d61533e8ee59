"""Images in and out, and image error, through OpenImageIO.

* EXR: float32 linear RGB (lossless for the renderer's values to float32 rounding).
* PNG: 8 bits per channel holding the *linear* values, round(255 x) clipped to
  [0, 1] (no sRGB curve, so the PNG is the EXR to within 0.5/255).
* TIFF (``.tif``, ``.tiff``): 16 bits per channel, round(65535 x) of the linear
  values clipped to [0, 1].
* An error map for looking at (:func:`error_display`): the per-pixel error
  magnitude scaled to its maximum, in false colour, with a colour bar.
* Writing is atomic: a temporary file in the target folder, then a rename, so a
  failed run never leaves a half-written image.
* Error: RMS, PSNR = 20 log10(1 / RMS) (peak 1, linear RGB, alpha never compared),
  maximum absolute error and its pixel, from ``ImageBufAlgo.compare``; NaN pixels are
  counted separately (OIIO drops them from the mean and RMS); and the mean NVIDIA
  FLIP error (``ImageBufAlgo.FLIP_diff``, LDR mode) as the perceptual metric.
  :func:`psnr_db` is the same PSNR in float64 NumPy, without OpenImageIO (the image
  study's and the reproduction's figures).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from .atomic import atomic_path

__all__ = ["write_exr", "write_png", "write_tiff", "read_image", "compare_images",
           "ImageError", "error_map", "write_image", "IMAGE_SUFFIXES", "error_display",
           "psnr_db"]

#: Output formats by file suffix.
IMAGE_SUFFIXES = (".exr", ".png", ".tif", ".tiff")


def _oiio():
    """The OpenImageIO module, imported on first use (``import dse`` does not load it)."""
    import OpenImageIO as oiio
    return oiio


def _atomic_write(buf, path: Path, fmt) -> None:
    """Write ImageBuf ``buf`` to ``path`` as pixel type ``fmt``, atomically and with the
    same bytes for the same image; InputError when the folder is missing or OIIO fails."""
    oiio = _oiio()
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError("the output folder does not exist", source="command line",
                         value=str(path))
    # OpenImageIO stamps the write time into the file unless DateTime is set (to empty):
    # the same image must give the same bytes.
    buf.specmod().attribute("DateTime", "")
    with atomic_path(path, suffix=path.suffix) as tmp:
        if not buf.write(str(tmp), fmt):
            raise InputError(f"cannot write the image: {buf.geterror() or oiio.geterror()}",
                             source="command line", value=str(path))


def _buf(rgb: np.ndarray):
    """An ImageBuf of ``rgb`` as float32 ((h, w) gets one channel)."""
    oiio = _oiio()
    arr = np.ascontiguousarray(np.asarray(rgb, dtype=np.float32))
    if arr.ndim == 2:
        arr = arr[:, :, None]
    return oiio.ImageBuf(arr)


def write_exr(path, rgb: np.ndarray) -> None:
    """Write ``rgb`` ((h, w, channels) or (h, w)) to ``path`` as a float EXR (linear,
    float32 channels)."""
    _atomic_write(_buf(rgb), Path(path), _oiio().FLOAT)


def write_png(path, rgb: np.ndarray) -> None:
    """Write ``rgb`` to ``path`` as an 8-bit PNG of the linear values (round(255 x) of the
    values clipped to [0, 1]; NaN as 0)."""
    oiio = _oiio()
    q = np.clip(np.floor(np.clip(np.nan_to_num(rgb, nan=0.0), 0.0, 1.0) * 255.0 + 0.5), 0, 255)
    arr = np.ascontiguousarray(q.astype(np.uint8))
    if arr.ndim == 2:
        arr = arr[:, :, None]
    _atomic_write(oiio.ImageBuf(arr), Path(path), oiio.UINT8)


def write_tiff(path, rgb: np.ndarray) -> None:
    """Write ``rgb`` to ``path`` as a 16-bit TIFF of the linear values (round(65535 x) of
    the values clipped to [0, 1]; NaN as 0)."""
    oiio = _oiio()
    q = np.floor(np.clip(np.nan_to_num(rgb, nan=0.0), 0.0, 1.0) * 65535.0 + 0.5)
    arr = np.ascontiguousarray(q.astype(np.uint16))
    if arr.ndim == 2:
        arr = arr[:, :, None]
    _atomic_write(oiio.ImageBuf(arr), Path(path), oiio.UINT16)


def write_image(path, rgb: np.ndarray) -> None:
    """Write ``rgb`` to ``path`` as EXR, PNG or TIFF by the file's suffix
    (:data:`IMAGE_SUFFIXES`); InputError for another suffix."""
    suffix = Path(path).suffix.lower()
    if suffix == ".exr":
        write_exr(path, rgb)
    elif suffix == ".png":
        write_png(path, rgb)
    elif suffix in (".tif", ".tiff"):
        write_tiff(path, rgb)
    else:
        raise InputError(f"must end in {', '.join(IMAGE_SUFFIXES)}", source="command line",
                         value=str(path))


#: Width in pixels of the colour bar beside a displayed error map.
BAR_PX = 12


def error_display(errors: np.ndarray) -> tuple[np.ndarray, float]:
    """(image, scale): the error magnitude (largest channel) divided by its maximum
    ``scale``, in false colour (matplotlib's magma: black 0 to pale yellow = scale), with a
    colour bar BAR_PX wide on the right (bottom 0, top = scale) after a 2-pixel gap.
    An all-zero error gives a black map and scale 0."""
    from matplotlib import colormaps
    mag = np.nan_to_num(np.max(np.asarray(errors, np.float64)[..., :3], axis=-1), nan=0.0)
    scale = float(mag.max()) if mag.size else 0.0
    unit = mag / scale if scale > 0 else np.zeros_like(mag)
    cmap = colormaps["magma"]
    img = cmap(unit)[..., :3]
    h = img.shape[0]
    ramp = np.linspace(1.0, 0.0, h)[:, None] * np.ones((1, BAR_PX))
    bar = cmap(ramp)[..., :3]
    gap = np.ones((h, 2, 3))
    return np.concatenate([img, gap, bar], axis=1), scale


def read_image(path) -> np.ndarray:
    """The image file at ``path`` as float64 (height, width, channels), 8- and 16-bit files
    scaled to [0, 1]; InputError when it is missing or unreadable."""
    oiio = _oiio()
    p = Path(path)
    if not p.is_file():
        raise InputError("image file not found", source=str(path))
    buf = oiio.ImageBuf(str(p))
    pixels = buf.get_pixels(oiio.FLOAT)
    if pixels is None or buf.has_error:
        raise InputError(f"cannot read the image: {buf.geterror()}", source=str(path))
    return np.asarray(pixels, dtype=np.float64)


@dataclass(frozen=True)
class ImageError:
    """Error of a test image against a reference (RGB, linear, peak 1)."""
    rms: float
    psnr_db: float
    max_error: float
    max_pixel: tuple[int, int]
    mean_error: float
    nan_count: int
    flip_mean: float


def compare_images(test: np.ndarray, ref: np.ndarray, flip: bool = True) -> ImageError:
    """The :class:`ImageError` of ``test`` against ``ref`` (arrays of the same (h, w, c),
    RGB compared, any alpha ignored): RMS, PSNR, max error and its pixel, mean error,
    NaN count and, with ``flip``, the mean FLIP error.  InputError when the sizes differ."""
    oiio = _oiio()
    test = np.asarray(test, dtype=np.float64)[..., :3]
    ref = np.asarray(ref, dtype=np.float64)[..., :3]
    if test.shape != ref.shape:
        raise InputError(f"image sizes differ: {test.shape[1]}x{test.shape[0]} against "
                         f"{ref.shape[1]}x{ref.shape[0]}", source="compare")
    nan_count = int(np.count_nonzero(np.isnan(test).any(axis=-1) | np.isnan(ref).any(axis=-1)))
    a, b = _buf(test), _buf(ref)
    h, w = test.shape[:2]
    roi = oiio.ROI(0, w, 0, h, 0, 1, 0, 3)
    cr = oiio.ImageBufAlgo.compare(a, b, 1e30, 1e30, roi=roi)
    rms = float(cr.rms_error)
    psnr = float("inf") if rms == 0 else float(20.0 * np.log10(1.0 / rms))
    flip_mean = float("nan")
    if flip:
        fa = _buf(np.clip(np.nan_to_num(ref, nan=0.0), 0, 1))
        fb = _buf(np.clip(np.nan_to_num(test, nan=0.0), 0, 1))
        fd = oiio.ImageBufAlgo.FLIP_diff(fa, fb, hdr=0)
        value = fd.spec().getattribute("FLIP:meanerror")
        flip_mean = float(value) if value is not None else float("nan")
    return ImageError(rms=rms, psnr_db=psnr, max_error=float(cr.maxerror),
                      max_pixel=(int(cr.maxx), int(cr.maxy)), mean_error=float(cr.meanerror),
                      nan_count=nan_count, flip_mean=flip_mean)


def psnr_db(test: np.ndarray, ref: np.ndarray) -> float | None:
    """20 log10(1 / RMS) of ``test`` against ``ref`` (arrays of one shape, every channel
    compared) in float64, in dB with peak 1; None when they are identical."""
    rms = float(np.sqrt(np.mean((np.asarray(test, float) - np.asarray(ref, float)) ** 2)))
    return None if rms == 0 else float(20 * np.log10(1.0 / rms))


def error_map(test: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """Per-pixel absolute error |test - ref| of the RGB channels, as an (h, w, 3) image."""
    return np.abs(np.asarray(test, np.float64)[..., :3] - np.asarray(ref, np.float64)[..., :3])
