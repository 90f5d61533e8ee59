"""Bank conflicts of a skewed volume memory: the memory cycles each ray costs.

A Cube-style skewed memory stores the volume once: voxel (x, y, z) lives in
module (x + y + z) mod M, M = ``vmu.nodes`` (n by default).  The n voxels of
an axis-parallel beam then fall in n different modules, so such a beam is
read in one cycle; an oblique ray is not so lucky.  For each dispatched ray
this module counts, per memory module, the accesses its samples make, and
the ray costs as many memory cycles as its busiest module (at least one: a
ray always passes the nodes in one address cycle, even when it reads
nothing).

Samples are the machine's own (``dse.geometry.setup_rays``): one on each plane
i = 0 ... n-1 of the ray's principal axis, in front of the eye (t_i > 0, as in
the renderer), at in-plane position ``entry + i * step``:

* discrete: the voxel (i, floor(b + 0.5), floor(c + 0.5));
* continuous: the 4 voxels (i, floor(b) + {0, 1}, floor(c) + {0, 1}).

A voxel outside the scene's volume is not stored, so it reads nothing and
costs no access.  On single-ported banks each read is one access; with
``vmu.split_banks`` a module is split by coordinate parity, so the reads one
sample makes in one module (at most two, of different parity) are one access.

Everything here is pure computation over ray set-ups: no voxel is read.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..geometry.compiled import bank_dims

__all__ = ["skewed_ray_cycles", "setup_cycles", "module_of", "beam_cycles"]

_DISCRETE, _CONTINUOUS = 0, 1


def beam_cycles(extent: int, modules: int) -> int:
    """Cycles of an axis-parallel beam of ``extent`` voxels on ``modules`` skewed modules.

    Along a beam two coordinates are fixed, so its voxels' modules are ``extent``
    consecutive residues mod ``modules``: each module gets floor or ceil of
    extent / modules of them, the busiest ceil(extent / modules) (one cycle when
    modules >= extent: conflict-free).  ``skewed_ray_cycles`` on a beam gives the
    same (tests/machine/test_skewed_memory.py); this is its closed form, for beams only.
    """
    return max(1, -(-extent // modules))


def module_of(x, y, z, modules: int):
    """The module of voxel (x, y, z) in a skewed memory of ``modules`` modules."""
    return (np.asarray(x) + np.asarray(y) + np.asarray(z)) % modules


@njit(cache=True, nogil=True)
def _plane_range(sign, o_a, n_planes, n_a):
    """Planes i with t_i = (i - o_a) / d_a > 0 and i inside the volume (0 <= i < n_a)."""
    hi = min(n_planes, n_a) - 1
    if sign > 0:
        lo = max(0, math.floor(o_a) + 1)
    else:
        lo = 0
        hi = min(hi, math.ceil(o_a) - 1)
    return lo, hi


@njit(cache=True, nogil=True)
def _count(axis, sign, o_a, entry, step, dims, n_planes, modules, mode, split, front_only,
           out, reads):
    counts = np.zeros(modules, dtype=np.int32)
    touched = np.empty(4 * n_planes + 4, dtype=np.int64)
    # (i + b + c) mod modules by table: i + b + c + 2 < 3 * max(n_planes, dims) + 3.
    top = n_planes
    for k in range(3):
        if dims[k] > top:
            top = dims[k]
    mod = np.empty(3 * top + 3, dtype=np.int64)
    for k in range(mod.shape[0]):
        mod[k] = k % modules
    for r in range(axis.shape[0]):
        a = axis[r]
        nb, nc, na = bank_dims(a, dims)
        if front_only:
            lo, hi = _plane_range(sign[r], o_a[r], n_planes, na)
        else:
            lo, hi = 0, min(n_planes, na) - 1
        eb, ec, sb, sc = entry[r, 0], entry[r, 1], step[r, 0], step[r, 1]
        nt = 0
        best = 0
        voxels = 0
        for i in range(lo, hi + 1):
            y = eb + i * sb
            z = ec + i * sc
            if mode == _DISCRETE:
                vb = math.floor(y + 0.5)
                vc = math.floor(z + 0.5)
                if vb < 0 or vb >= nb or vc < 0 or vc >= nc:
                    continue
                m = mod[i + vb + vc]
                voxels += 1
                if counts[m] == 0:
                    touched[nt] = m
                    nt += 1
                counts[m] += 1
                if counts[m] > best:
                    best = counts[m]
                continue
            fb = math.floor(y)
            fc = math.floor(z)
            # Which of the 4 voxels (fb + db, fc + dc) are stored (inside the volume).
            b0 = 0 <= fb < nb
            b1 = 0 <= fb + 1 < nb
            c0 = 0 <= fc < nc
            c1 = 0 <= fc + 1 < nc
            base = i + fb + fc
            # Reads per module offset 0, 1, 2 (voxel (db, dc) is in module base + db + dc).
            r0 = 1 if (b0 and c0) else 0
            r1 = (1 if (b1 and c0) else 0) + (1 if (b0 and c1) else 0)
            r2 = 1 if (b1 and c1) else 0
            voxels += r0 + r1 + r2
            for off in range(3):
                k = r0 if off == 0 else (r1 if off == 1 else r2)
                if k == 0:
                    continue
                if split:
                    k = 1
                m = mod[base + off]
                if counts[m] == 0:
                    touched[nt] = m
                    nt += 1
                counts[m] += k
                if counts[m] > best:
                    best = counts[m]
        out[r] = best if best > 0 else 1
        reads[r] = voxels
        for t in range(nt):
            counts[touched[t]] = 0


def skewed_ray_cycles(axis, sign, o_a, entry, step, dims, n_planes: int, modules: int,
                      interpolation: str, split_banks: bool,
                      front_only: bool = True, reads: np.ndarray | None = None) -> np.ndarray:
    """Memory cycles of each ray on a skewed memory (arrays of R rays, dispatch order).

    ``axis``, ``sign``: principal axis and direction along it; ``o_a``: the origin's
    coordinate on that axis; ``entry``, ``step``: (R, 2) in-plane position on plane 0
    and increment per plane (``RaySetup`` fields); ``dims``: the scene volume's
    (nx, ny, nz); ``n_planes``: planes sampled per ray (the machine's n); ``modules``:
    memory modules (the VMU node count); ``interpolation``: ``discrete``, or
    ``continuous`` / ``bilinear_literal`` (4 reads per sample); ``front_only``: count
    only samples in front of the eye (rays; beams read every plane).  Returns int64,
    one entry per ray, each >= 1.  ``reads``, when given (int64, R entries), receives
    each ray's voxel reads over all modules (stored voxels only; split banks read two
    voxels of one module in one access, still two reads).
    """
    if modules < 1 or n_planes < 1:
        raise ValueError("modules and n_planes must be >= 1")
    R = int(np.shape(axis)[0])
    out = np.empty(R, dtype=np.int64)
    if reads is None:
        reads = np.empty(R, dtype=np.int64)
    if R == 0:
        return out
    mode = _DISCRETE if interpolation == "discrete" else _CONTINUOUS
    _count(np.ascontiguousarray(axis, dtype=np.int64), np.ascontiguousarray(sign, dtype=np.int64),
           np.ascontiguousarray(o_a, dtype=np.float64),
           np.ascontiguousarray(entry, dtype=np.float64),
           np.ascontiguousarray(step, dtype=np.float64),
           np.asarray(dims, dtype=np.int64), int(n_planes), int(modules), mode,
           bool(split_banks), bool(front_only), out, reads)
    return out


def setup_cycles(setup, dims, n_planes: int, modules: int, interpolation: str,
                 split_banks: bool, reads: np.ndarray | None = None) -> np.ndarray:
    """:func:`skewed_ray_cycles` of a ``dse.geometry.RaySetup`` (rays in front of the eye;
    ``reads``: as there)."""
    axis = setup.axis.astype(np.intp)
    o_a = setup.origin[np.arange(len(setup)), axis]
    return skewed_ray_cycles(axis, setup.sign, o_a, setup.entry, setup.step, dims, n_planes,
                             modules, interpolation, split_banks, front_only=True,
                             reads=reads)
