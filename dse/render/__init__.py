"""The functional renderer: what image the machine produces, and a correct one to compare.

* :mod:`.emulator` -- the machine's datapath (RDP set-up, VMU sampling, c/alpha LUT,
  VCP tree, SP filters), float64 or fixed point.
* :mod:`.reference` -- a float64 trilinear ray caster with a fine uniform step.
* :mod:`.compare` -- the machine's image beside the reference's (``render_image``, which
  ``import dse`` offers as ``dse.render_image``) and the files ``dse render`` writes.
* :mod:`.sweep` -- a sweep point's image metrics (:func:`image_metrics`).
* :mod:`.study` -- the image-error study of the reproduce report.
* :mod:`.transfer` (control points to LUT tables), :mod:`.synthetic` (generated volumes),
  :mod:`.volumes` (the Volume and the VMU banks), :mod:`.masks` (mask bits),
  :mod:`.fixedpoint` (LUT and VCP words), :mod:`.sp` (the SP's filters),
  :mod:`.leap` (empty-space leaping), :mod:`.budget` (memory a render needs),
  :mod:`.image` (RenderImage) -- the pieces; :mod:`.compiled` -- the numba loops.
* :mod:`.vtkref` -- VTK renderings (validation and the speed benchmark).

No module here opens a file: volumes are read by :mod:`dse.io.volume`, images are
written and compared by :mod:`dse.io.images` (:mod:`.compare` calls both).  Importing
this package is cheap (:mod:`.sweep` imports nothing heavy before it is called); the
numba code compiles (or loads from its cache) on first use.
"""

__all__ = ["image_metrics", "TIMING_ONLY_KEYS"]

from .sweep import TIMING_ONLY_KEYS, image_metrics
