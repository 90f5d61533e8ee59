"""The RDP's ray set-up in fixed point (``rdp.setup_bits: F``): what a hardware RDP computes.

The float64 set-up (``dse.geometry.raysetup``) divides, normalises and takes square roots
in double precision, which hardware cannot do cheaply.  With ``rdp.setup_bits: F`` every
quantity is an integer holding a multiple of 2^-F, and each step is one a small datapath
does exactly (the register-transfer twin, ``dse/rtl/rdp.py``, implements the same
integers; ``docs/rtl.md`` gives the arithmetic):

* the host (SCU) rounds the camera to six constant vectors once per frame (nearest,
  halves away from zero): the origin and the (unnormalised) direction of pixel (0, 0) and
  their increments per column and per row, so pixel (c, q) has
  o = O0 + c Oc + q Oq and d = D0 + c Dc + q Dq exactly (the RDP adds as it scans);
* principal axis a: the largest |d_a|, ties to the lower axis; sign: d_a > 0;
* steps s_b = trunc(d_b 2^F / d_a) (a restoring divider, one quotient bit a clock, the
  quotient's magnitude at most 2^F since |d_b| <= |d_a|), the same for c;
* entry on plane 0: e_b = o_b - floor((o_a s_b + 2^(F-1)) / 2^F);
* the box test, exact on these integers: the ray's part in front of the eye between the
  planes a = 0 and a = n_a - 1 is a segment in the (b, c) plane (end points: e, or
  e + (n_a - 1) s, or the origin's own (o_b, o_c) where the eye's plane cuts it); it is
  dispatched iff that segment meets the rectangle [0, n_b - 1] x [0, n_c - 1] (bounding
  boxes overlap and the segment's line does not leave all four corners strictly on one
  side: two products and a comparison per corner, no division);
* the Delta-d table: dd2 = 2^(2F) + s_b^2 + s_c^2 (Delta-d squared, exact) compared with the
  squared bin edges of [1, sqrt 3] rounded to 2F fraction bits: level = the number of edges
  k = 1 ... L-1 with dd2 >= T_k.

Everything here is numpy integer arithmetic (object arrays where a product could pass
64 bits), so the emulator and the timing model see exactly the rays the RTL dispatches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .camera import Camera

__all__ = ["FixedCamera", "fixed_camera", "FixedRays", "fixed_setup", "fixed_mask",
           "level_thresholds", "COORD_LIMIT_BITS"]

#: Coordinates (origin components, per-pixel increments times the screen) must stay below
#: 2^COORD_LIMIT_BITS voxels in magnitude (the RDP's registers: 32-bit words at F = 16).
COORD_LIMIT_BITS = 15


def _rnd(x) -> np.ndarray:
    """Nearest integer, halves away from zero (the host's rounding of the camera)."""
    x = np.asarray(x, dtype=np.float64)
    return (np.sign(x) * np.floor(np.abs(x) + 0.5)).astype(np.int64)


@dataclass(frozen=True)
class FixedCamera:
    """The six constant vectors the SCU gives the RDP (integers, multiples of 2^-F)."""
    bits: int
    o0: tuple
    oc: tuple
    oq: tuple
    d0: tuple
    dc: tuple
    dq: tuple
    width: int
    height: int

    def origin_direction(self, c: np.ndarray, q: np.ndarray):
        """(o, d): (P, 3) int64 arrays of the pixels (c, q)."""
        c = np.asarray(c, dtype=np.int64)[:, None]
        q = np.asarray(q, dtype=np.int64)[:, None]
        o = np.asarray(self.o0)[None, :] + c * np.asarray(self.oc) + q * np.asarray(self.oq)
        d = np.asarray(self.d0)[None, :] + c * np.asarray(self.dc) + q * np.asarray(self.dq)
        return o, d


def fixed_camera(camera: Camera, width: int, height: int, bits: int,
                 source: str = "(scene)") -> FixedCamera:
    """The camera rounded to F = ``bits`` fraction bits (see the module doc)."""
    from ..errors import InputError
    s = float(1 << bits)
    w, h = width, height
    r, u, f = camera.r, camera.u, camera.f
    # sx = (2c + 1 - w) / h, sy = (h - 2q - 1) / h (dse.geometry.compiled.pixel_ray).
    base = (1.0 - w) / h * r + (h - 1.0) / h * u
    per_c, per_q = 2.0 / h * r, -2.0 / h * u
    if camera.parallel:
        k = camera.parallel_scale
        o0, oc, oq = camera.eye + k * base, k * per_c, k * per_q
        d0, dc, dq = f, np.zeros(3), np.zeros(3)
    else:
        t = camera.tan_half_fov
        o0, oc, oq = camera.eye, np.zeros(3), np.zeros(3)
        d0, dc, dq = f + t * base, t * per_c, t * per_q
    vals = [_rnd(np.asarray(v) * s) for v in (o0, oc, oq, d0, dc, dq)]
    span = max(float(np.max(np.abs(o0))) + (w + h) * float(np.max(np.abs(oc) + np.abs(oq))),
               float(np.max(np.abs(d0))) + (w + h) * float(np.max(np.abs(dc) + np.abs(dq))))
    if span >= 2.0 ** COORD_LIMIT_BITS:
        raise InputError(f"needs the camera's coordinates below 2^{COORD_LIMIT_BITS} = "
                         f"{2 ** COORD_LIMIT_BITS} voxels (the fixed-point RDP's words); "
                         f"they reach {span:.0f}", source=source, key="rdp.setup_bits",
                         value=bits, fix="move the eye closer to the volume")
    return FixedCamera(bits, *(tuple(int(x) for x in v) for v in vals), width, height)


def level_thresholds(levels: int, bits: int) -> list[int]:
    """Squared Delta-d bin edges 1 + k (sqrt 3 - 1) / L, k = 1 ... L-1, at 2F fraction bits."""
    out = []
    for k in range(1, levels):
        edge = 1.0 + (math.sqrt(3.0) - 1.0) * k / levels
        out.append(int(math.floor(edge * edge * float(1 << (2 * bits)) + 0.5)))
    return out


@dataclass(frozen=True)
class FixedRays:
    """The fixed-point set-up of every pixel of some rows (arrays of length P, scan order).

    All coordinates are integers in units of 2^-bits.  ``hit``: dispatched; the rest is
    meaningful for dispatched pixels.
    """
    bits: int
    pixel: np.ndarray
    hit: np.ndarray
    axis: np.ndarray
    sign: np.ndarray
    o: np.ndarray          # (P, 3)
    d: np.ndarray          # (P, 3)
    entry: np.ndarray      # (P, 2)
    step: np.ndarray       # (P, 2)
    dd2: np.ndarray        # Delta-d squared, 2F fraction bits (object ints)

    def level(self, levels: int) -> np.ndarray:
        """The Delta-d table of each pixel's ray."""
        lv = np.zeros(self.pixel.shape[0], dtype=np.int64)
        for t in level_thresholds(levels, self.bits):
            lv += (self.dd2 >= t).astype(np.int64)
        return lv


def fixed_setup(fcam: FixedCamera, dims, rows: slice | None = None, culling: bool = True
                ) -> FixedRays:
    """The fixed-point RDP's set-up of every pixel of ``rows`` (all rows by default)."""
    w, h, F = fcam.width, fcam.height, fcam.bits
    q0, q1 = (0, h) if rows is None else (rows.start or 0, min(rows.stop, h))
    qq, cc = np.meshgrid(np.arange(q0, q1), np.arange(w), indexing="ij")
    cc, qq = cc.reshape(-1), qq.reshape(-1)
    o, d = fcam.origin_direction(cc, qq)
    P = cc.shape[0]
    ad = np.abs(d)
    axis = np.zeros(P, dtype=np.int64)
    axis[ad[:, 1] > ad[:, 0]] = 1
    axis[ad[np.arange(P), 2] > ad[np.arange(P), axis]] = 2
    ar = np.arange(P)
    bax = np.where(axis == 0, 1, 0)
    cax = np.where(axis == 2, 1, 2)
    da, db, dc_ = d[ar, axis], d[ar, bax], d[ar, cax]
    sign = np.where(da > 0, 1, -1).astype(np.int64)

    def step(dn):
        qv = (np.abs(dn) << F) // np.abs(da)
        return np.where((dn >= 0) == (da > 0), qv, -qv)

    sb, sc = step(db), step(dc_)
    oa, ob, oc_ = o[ar, axis], o[ar, bax], o[ar, cax]
    half = 1 << (F - 1)
    eb = ob - ((oa * sb + half) >> F)
    ec = oc_ - ((oa * sc + half) >> F)
    dims = np.asarray(dims, dtype=np.int64)
    na, nb, nc = dims[axis] - 1, dims[bax] - 1, dims[cax] - 1   # box edges, voxels
    hit = np.ones(P, dtype=bool) if not culling else _box_test(
        sign, oa, ob, oc_, eb, ec, sb, sc, na, nb, nc, F)
    obj = lambda x: x.astype(object)           # noqa: E731  exact products
    dd2 = (1 << (2 * F)) + obj(sb) * obj(sb) + obj(sc) * obj(sc)
    return FixedRays(F, qq * w + cc, hit, axis, sign, o, d, np.stack([eb, ec], 1),
                     np.stack([sb, sc], 1), dd2)


def _box_test(sign, oa, ob, oc, eb, ec, sb, sc, na, nb, nc, F):
    """Does the ray's part in front of the eye meet the closed box?  (integers, exact)"""
    one = 1 << F
    ha, hb, hc = na * one, nb * one, nc * one
    far_b, far_c = eb + na * sb, ec + na * sc          # on plane a = n_a - 1
    pos = sign > 0
    # Front part of the a-range [0, h_a]: (o_a, h_a] going up, [0, o_a) going down.
    nonempty = np.where(pos, oa < ha, oa > 0)
    # Segment end points (b, c): the plane-0 end, the far-plane end, or the eye's own.
    eye_lo = pos & (oa > 0)           # going up from inside the slab: starts at the eye
    eye_hi = ~pos & (oa < ha)         # going down from inside: ends at the eye
    p0b = np.where(eye_lo, ob, eb)
    p0c = np.where(eye_lo, oc, ec)
    p1b = np.where(eye_hi, ob, far_b)
    p1c = np.where(eye_hi, oc, far_c)
    bbox = ((np.minimum(p0b, p1b) <= hb) & (np.maximum(p0b, p1b) >= 0)
            & (np.minimum(p0c, p1c) <= hc) & (np.maximum(p0c, p1c) >= 0))
    o_ = lambda x: np.asarray(x).astype(object)    # noqa: E731  products pass 64 bits
    e_b, e_c = o_(p1b - p0b), o_(p1c - p0c)
    c0 = e_b * o_(p0c) - e_c * o_(p0b)
    crs = [e_b * o_(kc) - e_c * o_(kb) - c0
           for kb, kc in ((0, 0), (hb, 0), (0, hc), (hb, hc))]
    all_pos = np.ones(sign.shape[0], dtype=bool)
    all_neg = np.ones(sign.shape[0], dtype=bool)
    for cr in crs:
        all_pos &= (cr > 0).astype(bool)
        all_neg &= (cr < 0).astype(bool)
    return nonempty & bbox & ~all_pos & ~all_neg


def fixed_mask(camera: Camera, width: int, height: int, dims, bits: int,
               culling: bool = True) -> np.ndarray:
    """(height, width) dispatch mask of the fixed-point RDP."""
    if not culling:
        return np.ones((height, width), dtype=bool)
    fr = fixed_setup(fixed_camera(camera, width, height, bits), dims, None, True)
    return fr.hit.reshape(height, width)
