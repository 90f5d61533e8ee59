"""Page-mode DRAM: what each ray's reads cost when a bank's open row is kept.

``memory.kind: page_dram`` (docs/machine-model.md, "Page-mode DRAM").  Node k of the
VMU has three banks (X, Y, Z), each a page-mode DRAM whose row holds
``memory.row_voxels`` consecutive voxels in the bank's address order:

    address = (i // nodes) * n^2 + b * n + c

for the sample on plane i at in-plane voxel (b, c) (the in-plane axes in increasing
index order, c fastest; i // nodes: which of the node's planes).  A read costs
``memory.page_hit_ns`` when the bank's previous read was in the same row (a page
hit), ``memory.cycle_ns`` otherwise (a row miss: precharge and a new row).  A node
reads its samples of a ray one after the other; the nodes work at once, so the ray
costs its slowest node's sum (at least one page hit: a ray always passes the nodes).
Rays are costed in scan order, each bank keeping its open row from ray to ray and
frame to frame (the frame's first ray starts with every row closed).

Samples are the machine's own (``dse.geometry.setup_rays``), in front of the eye and
inside the scene's volume as in ``dse.machine.skew``: discrete, the voxel
(i, floor(b + 0.5), floor(c + 0.5)); continuous, the 4 voxels (i, floor(b) + {0, 1},
floor(c) + {0, 1}) read in that order (b, then c).  Nothing here reads a voxel.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..geometry.compiled import bank_dims
from .skew import _plane_range

__all__ = ["page_dram_ray_ps"]


@njit(cache=True, nogil=True)
def _access(open_row, node, a, addr, row_voxels, hit_ps, miss_ps):
    row = addr // row_voxels
    if open_row[node, a] == row:
        return hit_ps
    open_row[node, a] = row
    return miss_ps


@njit(cache=True, nogil=True)
def _costs(axis, sign, o_a, entry, step, dims, n, nodes, continuous, row_voxels, hit_ps,
           miss_ps, out, reads):
    open_row = np.full((nodes, 3), -1, dtype=np.int64)
    node_ps = np.zeros(nodes, dtype=np.int64)
    nn = np.int64(n) * np.int64(n)
    for r in range(axis.shape[0]):
        a = axis[r]
        nb, nc, na = bank_dims(a, dims)
        lo, hi = _plane_range(sign[r], o_a[r], n, na)
        eb, ec, sb, sc = entry[r, 0], entry[r, 1], step[r, 0], step[r, 1]
        for k in range(nodes):
            node_ps[k] = 0
        voxels = 0
        for i in range(lo, hi + 1):
            node = i % nodes
            base = np.int64(i // nodes) * nn
            y = eb + i * sb
            z = ec + i * sc
            if not continuous:
                vb = math.floor(y + 0.5)
                vc = math.floor(z + 0.5)
                if vb < 0 or vb >= nb or vc < 0 or vc >= nc:
                    continue
                voxels += 1
                node_ps[node] += _access(open_row, node, a, base + vb * n + vc, row_voxels,
                                         hit_ps, miss_ps)
                continue
            fb = math.floor(y)
            fc = math.floor(z)
            for db in range(2):
                for dc in range(2):
                    vb = fb + db
                    vc = fc + dc
                    if vb < 0 or vb >= nb or vc < 0 or vc >= nc:
                        continue
                    voxels += 1
                    node_ps[node] += _access(open_row, node, a, base + vb * n + vc,
                                             row_voxels, hit_ps, miss_ps)
        best = 0
        for k in range(nodes):
            if node_ps[k] > best:
                best = node_ps[k]
        out[r] = best if best > 0 else hit_ps
        reads[r] = voxels


def page_dram_ray_ps(setup, dims, n: int, nodes: int, interpolation: str, row_voxels: int,
                     hit_ps: int, miss_ps: int, reads: np.ndarray | None = None) -> np.ndarray:
    """PVM time (ps) of each ray of a ``dse.geometry.RaySetup``, in the given (scan) order;
    ``reads``, when given (int64, one entry a ray), receives each ray's voxel reads over
    all nodes."""
    R = len(setup)
    out = np.empty(R, dtype=np.int64)
    if reads is None:
        reads = np.empty(R, dtype=np.int64)
    if R == 0:
        return out
    axis = setup.axis.astype(np.int64)
    o_a = setup.origin[np.arange(R), setup.axis.astype(np.intp)]
    _costs(axis, np.ascontiguousarray(setup.sign, dtype=np.int64),
           np.ascontiguousarray(o_a, dtype=np.float64),
           np.ascontiguousarray(setup.entry, dtype=np.float64),
           np.ascontiguousarray(setup.step, dtype=np.float64),
           np.asarray(dims, dtype=np.int64), int(n), int(nodes),
           interpolation != "discrete", int(row_voxels), int(hit_ps), int(miss_ps), out,
           reads)
    return out
