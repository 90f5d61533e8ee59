"""Ray / closed-box intersection (slab test), vectorised and exact at the edges.

A volume of nx x ny x nz voxels occupies the closed box [0, nx-1] x [0, ny-1] x
[0, nz-1].  A ray o + t d meets it when some t > 0 lies in the box: the box
test is ``t_far >= max(t_near, 0)`` and ``t_far > 0``.  A ray starting inside the
box meets it; a ray grazing a face, an edge or a corner meets it (the box is
closed).  Direction components equal to zero are handled without 0/0: the ray
is then inside that slab for all t or for none.
"""

from __future__ import annotations

import numpy as np

__all__ = ["slab_interval", "meets_box"]


def slab_interval(origins: np.ndarray, dirs: np.ndarray, hi: np.ndarray):
    """Parametric interval [t_near, t_far] of each ray inside the box [0, hi].

    Returns ``(t_near, t_far)`` arrays of the rays' leading shape; empty
    intervals have t_near > t_far (possibly +-inf).
    """
    from .compiled import slab_into
    shape = origins.shape[:-1]
    o = np.ascontiguousarray(origins, dtype=np.float64).reshape(-1, 3)
    d = np.ascontiguousarray(dirs, dtype=np.float64).reshape(-1, 3)
    t_near = np.empty(o.shape[0])
    t_far = np.empty(o.shape[0])
    slab_into(o, d, np.ascontiguousarray(hi, dtype=np.float64), t_near, t_far)
    return t_near.reshape(shape), t_far.reshape(shape)


def meets_box(origins: np.ndarray, dirs: np.ndarray, dims) -> np.ndarray:
    """Boolean mask: does the part t > 0 of each ray cross the closed volume box?"""
    hi = np.asarray(dims, dtype=np.float64) - 1.0
    t_near, t_far = slab_interval(origins, dirs, hi)
    return (t_far > 0.0) & (t_far >= np.maximum(t_near, 0.0))
