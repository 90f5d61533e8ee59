"""The functional renderer: what image the machine produces, and a correct one to compare.

* :mod:`.emulator` -- the machine's datapath (RDP set-up, VMU sampling, c/alpha LUT,
  VCP tree, SP filters), float64 or fixed point.
* :mod:`.reference` -- a float64 trilinear ray caster with a fine uniform step.
* :mod:`.transfer`, :mod:`.synthetic`, :mod:`.masks`, :mod:`.volumes`, :mod:`.sp`,
  :mod:`.fixedpoint` -- the pieces; :mod:`.kernels` -- the compiled loops.
* :mod:`.vtkref` -- VTK renderings (validation and the speed benchmark).
* :mod:`.study` -- the image-error study of the reproduce report.

Nothing here opens a file: volumes are read by :mod:`dse.io.volume`, images are
written and compared by :mod:`dse.io.images`.  Importing this package is cheap; the
numba kernels compile (or load from their cache) on first use.
"""

__all__ = ["image_metrics", "TIMING_ONLY_KEYS"]

from .sweep import TIMING_ONLY_KEYS  # noqa: E402  (a tuple: importing it is cheap)


def image_metrics(cfg, scene, *, base_dir=None, outputs=("image",)):
    """The sweep's entry point: see :func:`dse.render.sweep.image_metrics`."""
    from .sweep import image_metrics as _image_metrics
    return _image_metrics(cfg, scene, base_dir=base_dir, outputs=outputs)
