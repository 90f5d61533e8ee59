"""The numba-compiled loops behind the camera, box test and ray set-up (cached on disk).

These are the single implementation of the formulas documented in
``docs/conventions.md``; ``camera.pixel_rays``, ``box.slab_interval`` and
``raysetup.setup_rays`` are thin numpy-facing wrappers.  The arithmetic is
written in the same order as the documented formulas so results are
reproducible to the last bit on every run.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

__all__ = ["pixel_ray", "slab", "ray_dispatched", "ray_params", "in_plane_axes", "bank_dims",
           "pixel_rays_into",
           "slab_into", "mask_into", "setup_into", "mask_into_serial",
           "setup_into_serial"]


@njit(cache=True, inline="always")
def pixel_ray(c, q, width, height, eye, f, r, u, tan_half, parallel, scale, o, d):
    """Origin ``o`` and unit direction ``d`` (length-3 outputs) of pixel (c, q)."""
    sx = (2.0 * (c + 0.5) / width - 1.0) * (width / height)
    sy = 1.0 - 2.0 * (q + 0.5) / height
    if parallel:
        for a in range(3):
            o[a] = eye[a] + scale * (sx * r[a] + sy * u[a])
            d[a] = f[a]
    else:
        for a in range(3):
            o[a] = eye[a]
            d[a] = f[a] + tan_half * (sx * r[a] + sy * u[a])
        norm = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        for a in range(3):
            d[a] = d[a] / norm


@njit(cache=True, inline="always")
def slab(o, d, hi):
    """(t_near, t_far) of the ray o + t d in the closed box [0, hi]; empty if t_near > t_far."""
    t_near = -np.inf
    t_far = np.inf
    for a in range(3):
        if d[a] == 0.0:
            if not (o[a] >= 0.0 and o[a] <= hi[a]):
                return np.inf, -np.inf
            continue
        # divide (not multiply by 1/d): grazing rays land exactly on the face
        t0 = (0.0 - o[a]) / d[a]
        t1 = (hi[a] - o[a]) / d[a]
        lo = t0 if t0 < t1 else t1
        up = t1 if t0 < t1 else t0
        if lo > t_near:
            t_near = lo
        if up < t_far:
            t_far = up
    return t_near, t_far


@njit(cache=True, parallel=True)
def pixel_rays_into(width, height, q0, q1, eye, f, r, u, tan_half, parallel, scale,
                      origins, dirs):
    """Fill (rows, width, 3) origins and directions for rows q0 ... q1-1."""
    for qi in prange(q1 - q0):
        for c in range(width):
            pixel_ray(c, q0 + qi, width, height, eye, f, r, u, tan_half, parallel, scale,
                      origins[qi, c], dirs[qi, c])


@njit(cache=True, parallel=True)
def slab_into(origins, dirs, hi, t_near, t_far):
    """Slab intervals of many rays ((R, 3) arrays)."""
    for k in prange(origins.shape[0]):
        tn, tf = slab(origins[k], dirs[k], hi)
        t_near[k] = tn
        t_far[k] = tf


@njit(cache=True, inline="always")
def ray_dispatched(o, d, hi):
    """Whether the RDP dispatches the ray o + t d: it meets the closed box [0, hi] in front
    of the eye (t_far > 0 and t_far >= max(t_near, 0)).  Returns (dispatched, t_near, t_far)."""
    tn, tf = slab(o, d, hi)
    return tf > 0.0 and tf >= (tn if tn > 0.0 else 0.0), tn, tf


@njit(cache=True, inline="always")
def in_plane_axes(a):
    """The in-plane axes (b, c) of principal axis a, in increasing order (``IN_PLANE_AXES``)."""
    return (1 if a == 0 else 0), (1 if a == 2 else 2)


@njit(cache=True, inline="always")
def bank_dims(a, dims):
    """(n_b, n_c, n_a): the shape of the VMU bank of principal axis a, indexed [b, c, i]
    (``dse.render.volumes.machine_banks``), for a volume of ``dims`` [x, y, z]."""
    b, c = in_plane_axes(a)
    return dims[b], dims[c], dims[a]


@njit(cache=True, inline="always")
def ray_params(o, d):
    """What the RDP tells a ray's VMU nodes: (axis, sign, entry_b, entry_c, step_b, step_c,
    delta_d).  Principal axis: largest |d_a|, ties to the lower axis; (b, c) are the other
    two axes in increasing order; entry is the ray's in-plane position on plane 0."""
    a = 0
    if abs(d[1]) > abs(d[a]):
        a = 1
    if abs(d[2]) > abs(d[a]):
        a = 2
    b, cc = in_plane_axes(a)
    t0 = (0.0 - o[a]) / d[a]
    sg = 1 if d[a] > 0.0 else -1
    dd = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / abs(d[a])
    return (a, sg, o[b] + t0 * d[b], o[cc] + t0 * d[cc], d[b] / d[a], d[cc] / d[a], dd)


def _mask(width, height, q0, q1, eye, f, r, u, tan_half, parallel, scale, hi, keep):
    """keep[k] for every pixel k of rows q0 ... q1-1: does its ray meet the closed box?"""
    for qi in prange(q1 - q0):
        o = np.empty(3)
        d = np.empty(3)
        for c in range(width):
            pixel_ray(c, q0 + qi, width, height, eye, f, r, u, tan_half, parallel, scale, o, d)
            keep[qi * width + c] = ray_dispatched(o, d, hi)[0]


def _setup(width, height, q0, q1, eye, f, r, u, tan_half, parallel, scale, hi, slot,
                 origin, direction, t_near, t_far, axis, sign, entry, step, delta_d):
    """Everything the RDP computes for each dispatched pixel k, written at ``slot[k]``
    (pixels with slot -1 are skipped).  Principal axis: largest |d_a|, ties to the lower axis.
    """
    for qi in prange(q1 - q0):
        o = np.empty(3)
        d = np.empty(3)
        for c in range(width):
            j = slot[qi * width + c]
            if j < 0:
                continue
            pixel_ray(c, q0 + qi, width, height, eye, f, r, u, tan_half, parallel, scale, o, d)
            tn, tf = slab(o, d, hi)
            a, sg, eb, ec, sb, sc, dd = ray_params(o, d)
            for m in range(3):
                origin[j, m] = o[m]
                direction[j, m] = d[m]
            t_near[j] = tn
            t_far[j] = tf
            axis[j] = a
            sign[j] = sg
            entry[j, 0] = eb
            entry[j, 1] = ec
            step[j, 0] = sb
            step[j, 1] = sc
            delta_d[j] = dd


# The set-up is compiled twice from the same source: threaded for a whole screen, and
# serial for a band of rows, whose caller (the renderer) already runs bands in parallel
# and would otherwise have two thread pools fight over two cores.
mask_into = njit(cache=True, parallel=True)(_mask)
setup_into = njit(cache=True, parallel=True)(_setup)
mask_into_serial = njit(cache=True, nogil=True)(_mask)      # callers may run bands in threads
setup_into_serial = njit(cache=True, nogil=True)(_setup)
