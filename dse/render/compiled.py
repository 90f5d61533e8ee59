"""The numba-compiled loops of the machine emulator and the reference ray caster.

Compiled with ``cache=True`` so that a second process loads the machine code
instead of compiling again.  The machine loops run one band of rays each and
release the GIL (the emulator spreads bands over threads); the reference loop
is parallel itself, dealing blocks of consecutive rays (neighbouring pixels reuse
the same cache lines) to its chunks round-robin so both cores get rays from the
whole screen.

Where a value is read from a bank the index arithmetic is unsigned: the run of
planes read that way was checked to lie inside the volume, and unsigned indices
spare the negative-index handling of every access.

Nothing here knows about configs: the emulator and the reference prepare plain
arrays and flags.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..geometry.compiled import bank_dims, in_plane_axes, pixel_ray, ray_dispatched, ray_params
from .transfer import SQRT3

__all__ = ["machine_rays", "machine_band_fast", "reference_rays", "BLOCK_RAYS", "N_CHUNKS",
           "SKIP_SHIFT", "SKIP_BLOCK", "TILE"]

BLOCK_RAYS = 32
#: Columns per tile of the fused machine loop's pixel order.
TILE = 8
N_CHUNKS = 64
STACK = 72
#: Empty-space leaping works on blocks of SKIP_BLOCK^3 voxels (SKIP_BLOCK = 2^SKIP_SHIFT).
SKIP_SHIFT = 2
SKIP_BLOCK = 1 << SKIP_SHIFT
#: A ray with at least this many kept samples gets its whole exact-mode LUT at once.
TABLE_MIN = 48
# Taylor coefficients of exp: 1/3!, 1/4!.
C3 = 1.0 / 6.0
C4 = 1.0 / 24.0

INTERP_DISCRETE = 0
INTERP_CONTINUOUS = 1
INTERP_LITERAL = 2


@njit(cache=True, inline="always")
def _q(x, s):
    """Round to the word grid k / s (s = 2^b - 1), saturating to [0, 1]; s == 0: float64."""
    if s == 0.0:
        return x
    y = math.floor(x * s + 0.5) / s
    if y > 1.0:
        return 1.0
    if y < 0.0:
        return 0.0
    return y


@njit(cache=True, inline="always")
def _read(flat, off, nb, nc, na, ib, ic, i):
    """Voxel [ib, ic, i] of the bank stored from ``flat[off]`` (shape (nb, nc, na)); 0 outside."""
    if i >= 0 and i < na and ib >= 0 and ib < nb and ic >= 0 and ic < nc:
        return flat[np.uint64(off + (ib * nc + ic) * na + i)]
    return np.uint8(0)


@njit(cache=True, inline="always")
def _bilinear(v0, v1, v2, v3, x, w, interp):
    """The RALU's value on a plane, as the LUT address (nearest integer, halves up, 0 ... 255)."""
    if interp == INTERP_LITERAL:
        # The paper's printed weights: the first has an extra -2xy (they sum to 1 - 2xy).
        val = (((1.0 - x) * (1.0 - w) - 2.0 * x * w) * v0 + x * (1.0 - w) * v1
               + (1.0 - x) * w * v2 + x * w * v3)
    else:
        # (1-x)(1-y) v0 + x(1-y) v1 + (1-x) y v2 + x y v3, as two lerps and a lerp.
        p = v0 + x * (v1 - v0)
        q = v2 + x * (v3 - v2)
        val = p + w * (q - p)
    k = math.floor(val + 0.5)
    if k < 0.0:
        return np.int64(0)
    if k > 255.0:
        return np.int64(255)
    return np.int64(k)


@njit(cache=True, inline="always")
def _sample(flat, off, nb, nc, na, interp, y, z, i):
    """The voxel value the VMU node of plane i delivers (the LUT address, 0 ... 255).

    Discrete: the voxel floor(c + 0.5) on each in-plane axis.  Continuous: bilinear of
    the 4 voxels around the sample on its plane.  Voxels outside the volume read 0.
    """
    if interp == INTERP_DISCRETE:
        return np.int64(_read(flat, off, nb, nc, na, int(math.floor(y + 0.5)),
                              int(math.floor(z + 0.5)), i))
    fy = math.floor(y)
    fz = math.floor(z)
    iy = int(fy)
    iz = int(fz)
    v0 = float(_read(flat, off, nb, nc, na, iy, iz, i))
    v1 = float(_read(flat, off, nb, nc, na, iy + 1, iz, i))
    v2 = float(_read(flat, off, nb, nc, na, iy, iz + 1, i))
    v3 = float(_read(flat, off, nb, nc, na, iy + 1, iz + 1, i))
    return _bilinear(v0, v1, v2, v3, y - fy, z - fz, interp)


@njit(cache=True, inline="always")
def _inside(eb, sb, ec, sc, fi, off, hb, hc, i, na):
    """Whether the sample of plane i (float fi) has its whole footprint inside the volume:
    0 <= c + off < h on both in-plane axes (discrete: off 0.5, h = n; bilinear: off 0,
    h = n - 1), and i < na."""
    ub = eb + fi * sb + off
    uc = ec + fi * sc + off
    return ub >= 0.0 and uc >= 0.0 and ub < hb and uc < hc and i < na


@njit(cache=True)
def _tree_insert(lev, q, k0, k1, k2, a, st_lev, st_par, st_k, st_a, sp, arity, vs):
    """Insert a complete node (level ``lev``, index ``q``) into the streaming VCP tree."""
    while True:
        parent = q // arity
        if sp > 0 and st_lev[sp - 1] == lev and st_par[sp - 1] == parent:
            j = sp - 1
            an = st_a[j]
            st_k[j, 0] = _q(st_k[j, 0] + an * k0, vs)
            st_k[j, 1] = _q(st_k[j, 1] + an * k1, vs)
            st_k[j, 2] = _q(st_k[j, 2] + an * k2, vs)
            st_a[j] = _q(an * a, vs)
        else:
            st_lev[sp] = lev
            st_par[sp] = parent
            st_k[sp, 0] = k0
            st_k[sp, 1] = k1
            st_k[sp, 2] = k2
            st_a[sp] = a
            sp += 1
        if q % arity == arity - 1:
            # Last child: the node is complete; carry it one level up.
            sp -= 1
            k0 = st_k[sp, 0]
            k1 = st_k[sp, 1]
            k2 = st_k[sp, 2]
            a = st_a[sp]
            lev += 1
            q = parent
        else:
            return sp


@njit(cache=True)
def _tree_flush(p, pow_a, st_lev, st_par, st_k, st_a, sp, arity, vs):
    """Close every partial node that ends at or before leaf position p (its other leaves are
    transparent identities, which change nothing even in fixed point)."""
    while sp > 0:
        j = sp - 1
        lev = st_lev[j]
        if (st_par[j] + 1) * pow_a[lev + 1] <= p:
            sp -= 1
            sp = _tree_insert(lev + 1, st_par[sp], st_k[sp, 0], st_k[sp, 1], st_k[sp, 2],
                              st_a[sp], st_lev, st_par, st_k, st_a, sp, arity, vs)
        else:
            break
    return sp


@njit(cache=True, inline="always")
def _plane_range(e, s, lo, hi, i0, i1):
    """Planes i in [i0, i1] where e + i s may lie in [lo, hi] (one plane of margin)."""
    if s == 0.0:
        if e < lo or e > hi:
            return 1, 0
        return i0, i1
    u = (lo - e) / s
    v = (hi - e) / s
    if u > v:
        u, v = v, u
    # A step of 1e-17 puts the ends near +-1e19 planes, past what an int holds; planes are
    # counted in far fewer than 1e15, so clamping there changes no range.
    u = min(max(u, -1e15), 1e15)
    v = min(max(v, -1e15), 1e15)
    a = int(math.floor(u)) - 1
    b = int(math.ceil(v)) + 1
    return max(a, i0), min(b, i1)


@njit(cache=True, inline="always")
def _ray_planes(sg, oa, eb, sb, ec, sc, nb, nc, na, n_planes, interp, diff, zero_null):
    """The planes a ray samples, in ray order, and the run of them read without tests.

    Returns (count, i_first, k_lo, k_hi): plane i_first + k sign for k < count; for
    k_lo <= k <= k_hi the sample's whole footprint is inside the volume (positions are
    monotonic in i, so those planes form one run; it is found with the exact formula).
    """
    # Planes in front of the eye: t_i = (i - o_a) / d_a > 0.
    if sg > 0:
        i_lo = max(0, int(math.floor(oa)) + 1)
        i_hi = n_planes - 1
    else:
        i_lo = 0
        i_hi = min(n_planes - 1, int(math.ceil(oa)) - 1)
    if zero_null:
        # Samples outside the volume read 0, which adds nothing: visit only the planes
        # whose sample can touch a voxel (the bounds tests decide for each sample).
        if interp == INTERP_DISCRETE:
            lob, hib, loc, hic = -0.5, nb - 0.5, -0.5, nc - 0.5
        else:
            lob, hib, loc, hic = -1.0, float(nb), -1.0, float(nc)
        i_hi = min(i_hi, na - 1 + (1 if diff else 0))
        i_lo, i_hi = _plane_range(eb, sb, lob, hib, i_lo, i_hi)
        i_lo, i_hi = _plane_range(ec, sc, loc, hic, i_lo, i_hi)
        if diff and i_lo <= i_hi:
            # The difference of the first sample past the volume is not zero.
            if sg > 0:
                i_hi = min(i_hi + 1, n_planes - 1)
            else:
                i_lo = max(i_lo - 1, 0)
    if i_lo > i_hi:
        return 0, 0, 0, -1
    count = i_hi - i_lo + 1
    i_first = i_lo if sg > 0 else i_hi
    sgf = float(sg)
    fi0 = float(i_first)
    if interp == INTERP_DISCRETE:
        hb, hc, off = float(nb), float(nc), 0.5
    else:
        hb, hc, off = float(nb - 1), float(nc - 1), 0.0
    k_lo = 0
    while k_lo < count and not _inside(eb, sb, ec, sc, fi0 + k_lo * sgf, off, hb, hc,
                                       i_first + k_lo * sg, na):
        k_lo += 1
    k_hi = count - 1
    while k_hi >= k_lo and not _inside(eb, sb, ec, sc, fi0 + k_hi * sgf, off, hb, hc,
                                       i_first + k_hi * sg, na):
        k_hi -= 1
    return count, i_first, k_lo, k_hi


@njit(cache=True, inline="always")
def _level_of(dd, levels):
    """The Delta-d table a ray selects: bins of equal width over [1, sqrt 3] (the formula of
    ``dse.render.transfer.delta_d_level_index``, for one ray)."""
    u = math.floor((dd - 1.0) / (SQRT3 - 1.0) * levels)
    if u < 0.0:
        return 0
    if u > levels - 1:
        return levels - 1
    return int(u)


@njit(cache=True, inline="always")
def _exact_alpha(tab, row, fine_flat, fine_row, eps, log_t0, v_lo, v_hi):
    """alpha' = alpha^dd of every value v in v_lo ... v_hi into ``tab[row + v]``, dd =
    fine_dd[j] + eps: alpha^fine_dd[j] (``fine_flat[fine_row + v]``, fine_row = 256 j)
    times the series of exp(eps log alpha) to the 4th power.  Unsigned indices, so the
    loop is vectorised."""
    urow = np.uint64(row)
    ufine = np.uint64(fine_row)
    for v in range(np.uint64(v_lo), np.uint64(v_hi + 1)):
        e = eps * log_t0[v]
        tab[urow + v] = fine_flat[ufine + v] * (1.0 + e * (1.0 + e * (0.5 + e * (C3 + e * C4))))


@njit(cache=True, inline="always")
def _blend(x, v, al, fdd, premult, c0, c1, c2, pk0, pk1, pk2, tr, zk):
    """Composite kept sample x (packed plane * 256 + value v, alpha' ``al``) behind the
    ray so far, near to far: K = c (1 - alpha') (translucent) or c fdd (premultiplied);
    zk, the plane of the first sample with alpha' < 1, is set once."""
    f = fdd if premult else 1.0 - al
    if zk < 0 and al < 1.0:
        zk = np.int64(x >> np.uint64(8))
    return (pk0 + tr * (c0[v] * f), pk1 + tr * (c1[v] * f), pk2 + tr * (c2[v] * f),
            tr * al, zk)


@njit(cache=True, inline="always")
def _content_planes(box, a_id, sg, i_first, count, eb, sb, ec, sc, interp):
    """The run k_a ... k_b of a ray's planes that can read a voxel of the content box
    ``box`` ([lo_x, lo_y, lo_z, hi_x, hi_y, hi_z], inclusive voxel indices of the voxels
    that are not exactly transparent; lo > hi: none; lo_x = -inf: every plane, for when
    value 0, which samples outside the volume read, is not transparent).  Every other
    sample reads a transparent voxel or a 0 that is transparent, so it may be passed
    over exactly.  A sample touches voxels within half a voxel (discrete) or
    one voxel (bilinear) of its position; _plane_range adds a plane of margin."""
    if box[0] == -np.inf:
        return 0, count - 1
    if box[0] > box[3]:
        return 0, -1
    ib, ic = in_plane_axes(a_id)
    mg = 0.5 if interp == INTERP_DISCRETE else 1.0
    lo = max(int(box[a_id]), 0)
    hi = int(box[3 + a_id])
    lo, hi = _plane_range(eb, sb, box[ib] - mg, box[3 + ib] + mg, lo, hi)
    lo, hi = _plane_range(ec, sc, box[ic] - mg, box[3 + ic] + mg, lo, hi)
    if lo > hi:
        return 0, -1
    if sg > 0:
        return max(lo - i_first, 0), min(hi - i_first, count - 1)
    return max(i_first - hi, 0), min(i_first - lo, count - 1)


@njit(cache=True, inline="always")
def _run_tested(flat, off, nb, nc, na, interp, buf, keep, m, eb, ec, sb, sc, i_first, sg,
                k0, k1):
    """The ray's samples k0 ... k1-1 (plane i_first + k sg) with bounds tests
    (:func:`_sample`: voxels outside the volume read 0), appended to ``buf`` as
    :func:`_run_discrete` does; returns m."""
    u8 = np.uint64(8)
    for k in range(k0, k1):
        ii = i_first + k * sg
        v = _sample(flat, off, nb, nc, na, interp, eb + float(ii) * sb, ec + float(ii) * sc, ii)
        uv = np.uint64(v)
        buf[np.uint64(m)] = (np.uint64(ii) << u8) | uv
        m += keep[uv]
    return m


@njit(cache=True, inline="always")
def _run_discrete(flat, off, buf, keep, m, eb, ec, sb, sc, s0, s1, ii, sg, n):
    """n discrete samples from plane ii on (step sg), all inside the bank stored from
    ``flat[off]``, appended to ``buf`` (packed i * 256 + v; m advances only for kept
    values); returns m."""
    u8 = np.uint64(8)
    for _ in range(n):
        fi = float(ii)
        ui = np.uint64(ii)
        uv = np.uint64(flat[off + np.uint64(eb + fi * sb + 0.5) * s0
                            + np.uint64(ec + fi * sc + 0.5) * s1 + ui])  # floor(c + 0.5)
        buf[np.uint64(m)] = (ui << u8) | uv
        m += keep[uv]
        ii += sg
    return m


@njit(cache=True, inline="always")
def _run_continuous(flat, off, buf, keep, m, eb, ec, sb, sc, s0, s1, ii, sg, n):
    """As :func:`_run_discrete`, with the bilinear value of the 4 voxels around each sample."""
    u8 = np.uint64(8)
    for _ in range(n):
        fi = float(ii)
        ui = np.uint64(ii)
        y = eb + fi * sb
        z = ec + fi * sc
        fy = math.floor(y)
        fz = math.floor(z)
        x = y - fy
        w = z - fz
        base = off + np.uint64(fy) * s0 + np.uint64(fz) * s1 + ui
        v0 = float(flat[base])
        v1 = float(flat[base + s0])
        v2 = float(flat[base + s1])
        v3 = float(flat[base + s0 + s1])
        p = v0 + x * (v1 - v0)
        q = v2 + x * (v3 - v2)
        # A convex combination of 0 ... 255: nearest integer, no clamp.
        uv = np.uint64(p + w * (q - p) + 0.5)
        buf[np.uint64(m)] = (ui << u8) | uv
        m += keep[uv]
        ii += sg
    return m


@njit(cache=True, nogil=True)
def machine_band_fast(width, height, q0, q1, eye, fw, rt, up, tan_half, parallel, scale, hi,
                      culling, rect, bank_flat, bank_off, skip_flat, skip_off, dims,
                      n_planes, interp, premult, color_t, null_v, zero_null, box, n_levels,
                      lev_dd, lev_a, fine_dd, fine_a, log_t0, out_rgb, out_z, out_samples):
    """The float64 datapath of the value model, near to far (discrete or continuous), for
    screen rows q0 ... q1-1, RDP set-up included; returns the number of rays dispatched.

    Writes pixel p = q * width + c of the whole-screen outputs ``out_rgb`` (P, 3),
    ``out_z`` and ``out_samples`` (background, inf and 0 where no ray is dispatched).
    With culling, pixels outside ``rect`` ([c_lo, c_hi, q_lo, q_hi], from
    ``dse.geometry.raysetup.screen_rect``: no ray there meets the box) are culled
    without their box test.  The three VMU banks are stored one after another in
    ``bank_flat`` (bank a from ``bank_off[a]``, indexed [b, c, i]), their skip grids in
    ``skip_flat`` (from ``skip_off[a]``); per ray only offsets change, never an array
    reference (references are counted atomically, which the two cores would fight over).
    Same results as :func:`machine_rays` with float64 words and sequential order; kept
    apart so its loops stay small.  Per pixel, in two passes:

    0. the RDP: the pixel's ray, culling (``ray_dispatched``) and the set-up
       (``ray_params``), the very functions ``dse.geometry.setup_rays`` runs;
    1. the VMU sample of every plane that can touch the content box (``box``, see
       :func:`_content_planes`), leaping over exactly transparent space inside the
       volume (the skip grids, exact: see dse/render/leap.py); samples whose LUT entry
       is exactly transparent (``null_v``) add nothing and are dropped without a branch,
       the kept ones are packed with their plane as i * 256 + v;
    2. the LUT entry of the ray's Delta-d: with ``n_levels`` > 0 the selected level's
       row (``lev_a`` (L, 256) alpha', ``lev_dd`` its Delta-d); in exact mode alpha^dd
       from ``fine_a[j]`` = alpha^fine_dd[j] (a fine grid of Delta-d) times the series
       of exp(eps log alpha) to the 4th power (``log_t0``: log alpha, 0 where alpha =
       0; |eps| <= 3.6e-4, so the first term left out is below 1e-16 relative for
       alpha >= 0.01 and far below the value itself for smaller alpha): for a ray with
       TABLE_MIN or more kept samples for every value that can be kept at once (a loop
       the compiler vectorises), else sample by sample; K = c (1 - alpha')
       (translucent) or c Delta-d (premultiplied);
    3. compositing, near to far.
    """
    fine_scale = (fine_dd.shape[0] - 1) / (fine_dd[fine_dd.shape[0] - 1] - fine_dd[0])
    fine_flat = fine_a.reshape(-1)
    # The LUT rows a ray can select: the levels' alpha' rows, then one row the exact mode
    # fills for each ray that composites through a table.
    exact_row = lev_a.shape[0] * 256
    tabs = np.ones(exact_row + 256)
    tabs[:exact_row] = lev_a.reshape(-1)
    c0 = np.ascontiguousarray(color_t[0])
    c1 = np.ascontiguousarray(color_t[1])
    c2 = np.ascontiguousarray(color_t[2])
    # Kept samples, packed as plane * 256 + value; unsigned, as are the look-up indices
    # (their arithmetic then needs no negative-index handling).
    buf = np.zeros(n_planes + 1, dtype=np.uint64)
    u255 = np.uint64(255)
    keep = np.zeros(256, dtype=np.int64)
    v_lo = 256
    v_hi = -1
    for v in range(256):
        if not null_v[v]:
            keep[v] = 1
            v_lo = min(v_lo, v)
            v_hi = max(v_hi, v)
    o = np.empty(3)
    d = np.empty(3)
    n_disp = 0
    for c_first in range(0, width, TILE):
        for q in range(q0, q1):
            for col in range(c_first, min(c_first + TILE, width)):
                px = q * width + col
                out_rgb[px, 0] = 0.0
                out_rgb[px, 1] = 0.0
                out_rgb[px, 2] = 0.0
                out_z[px] = np.inf
                out_samples[px] = 0
                if culling and (col < rect[0] or col > rect[1] or q < rect[2] or q > rect[3]):
                    continue
                pixel_ray(col, q, width, height, eye, fw, rt, up, tan_half, parallel, scale, o, d)
                if culling and not ray_dispatched(o, d, hi)[0]:
                    continue
                n_disp += 1
                a_id, sg, eb, ec, sb, sc, dd = ray_params(o, d)
                oa = o[a_id]
                da = d[a_id]
                nb, nc, na = bank_dims(a_id, dims)
                off = np.uint64(bank_off[a_id])
                goff = np.uint64(skip_off[a_id])
                count, i_first, k_lo, k_hi = _ray_planes(sg, oa, eb, sb, ec, sc, nb, nc, na,
                                                         n_planes, interp, False, zero_null)
                out_samples[px] = count
                if count == 0:
                    continue
                s0 = np.uint64(nc * na)
                s1 = np.uint64(na)
                # The skip grid of this bank: ceil(n / SKIP_BLOCK) blocks on each axis.
                t1 = np.uint64((na + SKIP_BLOCK - 1) >> SKIP_SHIFT)
                t0 = np.uint64((nc + SKIP_BLOCK - 1) >> SKIP_SHIFT) * t1
                # 1. Samples.  Planes before k_lo and after k_hi are read with bounds
                # tests (_sample); the run between is read without, in blocks, each block
                # starting with a look at the skip grid: may the ray leap from here?  Only
                # planes that can read a voxel of the content box can add anything.
                kc_lo, kc_hi = _content_planes(box, a_id, sg, i_first, count, eb, sb, ec,
                                               sc, interp)
                m = 0
                k_in = k_lo if k_lo < count else count
                m = _run_tested(bank_flat, off, nb, nc, na, interp, buf, keep, m, eb, ec, sb,
                                sc, i_first, sg, kc_lo, min(k_in, kc_hi + 1))
                k = max(k_lo, kc_lo)
                k_end = min(k_hi, kc_hi)
                gap = SKIP_BLOCK
                while k <= k_end:
                    ii = i_first + k * sg
                    fi = float(ii)
                    if interp == INTERP_DISCRETE:
                        ub = np.uint64(eb + fi * sb + 0.5)      # floor(c + 0.5), c + 0.5 >= 0
                        uc = np.uint64(ec + fi * sc + 0.5)
                    else:
                        ub = np.uint64(math.floor(eb + fi * sb))
                        uc = np.uint64(math.floor(ec + fi * sc))
                    jump = np.int64(skip_flat[goff + (ub >> SKIP_SHIFT) * t0
                                              + (uc >> SKIP_SHIFT) * t1
                                              + (np.uint64(ii) >> SKIP_SHIFT)])
                    if jump > 1:
                        k += min(jump, k_end + 1 - k)
                        gap = SKIP_BLOCK
                        continue
                    # No leap: look again SKIP_BLOCK planes on, then ever less often while
                    # the looks fail (up to every 8 blocks); a leap resets the gap.
                    end = min(k + gap, k_end + 1)
                    gap = min(2 * gap, 8 * SKIP_BLOCK)
                    if interp == INTERP_DISCRETE:
                        m = _run_discrete(bank_flat, off, buf, keep, m, eb, ec, sb, sc, s0, s1,
                                          ii, sg, end - k)
                    else:
                        m = _run_continuous(bank_flat, off, buf, keep, m, eb, ec, sb, sc, s0,
                                            s1, ii, sg, end - k)
                    k = end
                m = _run_tested(bank_flat, off, nb, nc, na, interp, buf, keep, m, eb, ec, sb,
                                sc, i_first, sg, max(k_hi + 1, k_in, kc_lo),
                                min(count, kc_hi + 1))
                if m == 0:
                    continue
                # 2. and 3.: the LUT stage and compositing.
                pk0 = 0.0
                pk1 = 0.0
                pk2 = 0.0
                tr = 1.0
                zk = -1
                if n_levels > 0 or m >= TABLE_MIN:
                    if n_levels > 0:
                        lvl = _level_of(dd, n_levels)
                        row = np.uint64(lvl * 256)
                        fdd = lev_dd[lvl]
                    else:
                        # alpha' of every value that can be kept, then through the table.
                        jr = min(max(int((dd - 1.0) * fine_scale + 0.5), 0),
                                 fine_dd.shape[0] - 1)
                        _exact_alpha(tabs, exact_row, fine_flat, jr * 256, dd - fine_dd[jr],
                                     log_t0, v_lo, v_hi)
                        row = np.uint64(exact_row)
                        fdd = dd
                    for j in range(m):
                        x = buf[np.uint64(j)]
                        v = x & u255
                        pk0, pk1, pk2, tr, zk = _blend(x, v, tabs[row + v], fdd, premult, c0,
                                                       c1, c2, pk0, pk1, pk2, tr, zk)
                else:
                    # Exact mode, few kept samples: alpha' of each as it comes (the same
                    # formula).
                    jr = min(max(int((dd - 1.0) * fine_scale + 0.5), 0), fine_dd.shape[0] - 1)
                    eps = dd - fine_dd[jr]
                    row = np.uint64(jr * 256)
                    for j in range(m):
                        x = buf[np.uint64(j)]
                        v = x & u255
                        e = eps * log_t0[v]
                        al = fine_flat[row + v] * (1.0 + e * (1.0 + e * (0.5 + e * (
                            C3 + e * C4))))
                        pk0, pk1, pk2, tr, zk = _blend(x, v, al, dd, premult, c0, c1, c2,
                                                       pk0, pk1, pk2, tr, zk)
                out_rgb[px, 0] = pk0
                out_rgb[px, 1] = pk1
                out_rgb[px, 2] = pk2
                if zk >= 0:
                    out_z[px] = (float(zk) - oa) / da
    return n_disp


@njit(cache=True, nogil=True)
def machine_rays(bank0, bank1, bank2, dims, n_planes, axis, sign, o_a, d_a, entry, step,
                 delta_d, level, interp, diff, premult, color, log_t, null_a, c_ok, zero_null,
                 lev_dd, lev_a, lev_kq, lev_aq, ls, vs, arity, n_leaves, pow_a, tree, ert_t,
                 ess, out_rgb, out_z, out_samples, fold_nodes=0):
    """Composite rays as the machine would (see docs/renderer.md); releases the GIL.

    Per ray r: principal axis ``axis[r]`` and its sign, origin and direction components
    along that axis ``o_a``/``d_a``, plane-0 entry point and per-plane step in the
    in-plane axes, Delta-d, and the Delta-d table ``level[r]`` (-1: exact; tables
    ``lev_*`` hold, per level, Delta-d, alpha' and the rounded K and alpha' of each value).
    ``log_t`` is log(transparency) per LUT entry (alpha^d = exp(d log alpha)).
    ``ls``/``vs`` are the LUT/VCP word scales (0: float64).  ``tree``: composite in the
    VCP's tree order (arity, n_leaves = arity^levels, pow_a[k] = arity^k); else near to
    far, stopping once the transparency falls to ``ert_t`` (-1: never).  ``fold_nodes``
    > 0 (a folded VMU, fewer nodes than planes): in tree order, the tree (over
    n_leaves = arity^levels of fold_nodes leaves) composites each pass of fold_nodes
    planes, and the pass accumulator composites the passes' results near to far
    (docs/machine-model.md, "Folded nodes").  ``ess`` > 0
    drops samples whose opacity is below it.  Results: out_rgb (R, 3), out_z (R,)
    (depth of the first sample with alpha' < 1, inf if none), out_samples (R,) plane
    samples the ray took.
    """
    n_rays = axis.shape[0]
    buf = np.zeros(n_planes + 2, dtype=np.int64)
    tag = np.full(257, -1, dtype=np.int64)
    cache_k = np.zeros((257, 3))
    cache_a = np.zeros(257)
    st_lev = np.zeros(STACK, dtype=np.int64)
    st_par = np.zeros(STACK, dtype=np.int64)
    st_k = np.zeros((STACK, 3))
    st_a = np.zeros(STACK)
    flat0 = bank0.reshape(-1)
    flat1 = bank1.reshape(-1)
    flat2 = bank2.reshape(-1)
    for r in range(n_rays):
        a_id = axis[r]
        flat = flat0 if a_id == 0 else (flat1 if a_id == 1 else flat2)
        nb, nc, na = bank_dims(a_id, dims)
        sg = np.int64(sign[r])
        oa = o_a[r]
        da = d_a[r]
        eb = entry[r, 0]
        ec = entry[r, 1]
        sb = step[r, 0]
        sc = step[r, 1]
        dd = delta_d[r]
        lvl = level[r]
        out_rgb[r, 0] = 0.0
        out_rgb[r, 1] = 0.0
        out_rgb[r, 2] = 0.0
        out_z[r] = np.inf
        count, i_first, k_lo, k_hi = _ray_planes(sg, oa, eb, sb, ec, sc, nb, nc, na,
                                                 n_planes, interp, diff, zero_null)
        out_samples[r] = count
        s0 = np.uint64(nc * na)
        s1 = np.uint64(na)
        sgf = float(sg)
        fi0 = float(i_first)
        # The VMU nodes: every plane's sample, in ray order ...
        for k in range(count):
            fi = fi0 + k * sgf
            if k >= k_lo and k <= k_hi:
                ui = np.uint64(i_first + k * sg)
                if interp == INTERP_DISCRETE:
                    ub = np.uint64(eb + fi * sb + 0.5)
                    uc = np.uint64(ec + fi * sc + 0.5)
                    buf[k] = flat[ub * s0 + uc * s1 + ui]
                else:
                    y = eb + fi * sb
                    z = ec + fi * sc
                    fy = math.floor(y)
                    fz = math.floor(z)
                    base = np.uint64(fy) * s0 + np.uint64(fz) * s1 + ui
                    buf[k] = _bilinear(float(flat[base]), float(flat[base + s0]),
                                       float(flat[base + s1]), float(flat[base + s0 + s1]),
                                       y - fy, z - fz, interp)
            else:
                buf[k] = _sample(flat, 0, nb, nc, na, interp, eb + fi * sb, ec + fi * sc,
                                 i_first + k * sg)
        # ... then the LUT stage and the VCP.
        prev = np.int64(0)
        if diff:
            ip = i_first - sg
            if ip >= 0 and ip < n_planes:
                prev = _sample(flat, 0, nb, nc, na, interp, eb + float(ip) * sb,
                               ec + float(ip) * sc, ip)
        pk0 = 0.0
        pk1 = 0.0
        pk2 = 0.0
        tr = 1.0
        zdepth = np.inf
        sp = 0
        cur_pass = -1
        for k in range(count):
            v = buf[k]
            cur_i = i_first + k * sg
            if diff:
                ia = abs(v - prev)
                prev = v
            else:
                ia = v
            if null_a[ia] and c_ok[v]:
                continue          # exactly transparent: an identity leaf
            # The LUT stage: K and alpha' of this ray's Delta-d table, rounded to its word.
            if not diff:
                if lvl >= 0:
                    k0 = lev_kq[lvl, v, 0]
                    k1 = lev_kq[lvl, v, 1]
                    k2 = lev_kq[lvl, v, 2]
                    al = lev_aq[lvl, v]
                else:
                    if tag[v] != r:
                        ax = math.exp(dd * log_t[v])
                        f = dd if premult else 1.0 - ax
                        cache_k[v, 0] = _q(color[v, 0] * f, ls)
                        cache_k[v, 1] = _q(color[v, 1] * f, ls)
                        cache_k[v, 2] = _q(color[v, 2] * f, ls)
                        cache_a[v] = _q(ax, ls)
                        tag[v] = r
                    k0 = cache_k[v, 0]
                    k1 = cache_k[v, 1]
                    k2 = cache_k[v, 2]
                    al = cache_a[v]
            else:
                if lvl >= 0:
                    ax = lev_a[lvl, ia]
                    f = lev_dd[lvl] if premult else 1.0 - ax
                else:
                    if tag[ia] != r:
                        cache_a[ia] = math.exp(dd * log_t[ia])
                        tag[ia] = r
                    ax = cache_a[ia]
                    f = dd if premult else 1.0 - ax
                k0 = _q(color[v, 0] * f, ls)
                k1 = _q(color[v, 1] * f, ls)
                k2 = _q(color[v, 2] * f, ls)
                al = _q(ax, ls)
            if ess > 0.0 and 1.0 - al < ess:
                continue          # empty-space skipping (approximate, off by default)
            if al < 1.0 and zdepth == np.inf:
                zdepth = (float(cur_i) - oa) / da
            if vs != 0.0:
                # A leaf enters the VCP as a VCP word.
                k0 = _q(k0, vs)
                k1 = _q(k1, vs)
                k2 = _q(k2, vs)
                al = _q(al, vs)
            if tree:
                if fold_nodes > 0:
                    kp = cur_i // fold_nodes
                    if kp != cur_pass:
                        if cur_pass >= 0:
                            # The pass is done: its root goes to the pass accumulator.
                            sp = _tree_flush(n_leaves, pow_a, st_lev, st_par, st_k, st_a, sp,
                                             arity, vs)
                            if sp > 0:
                                an = tr
                                pk0 = _q(pk0 + an * st_k[0, 0], vs)
                                pk1 = _q(pk1 + an * st_k[0, 1], vs)
                                pk2 = _q(pk2 + an * st_k[0, 2], vs)
                                tr = _q(an * st_a[0], vs)
                            sp = 0
                        cur_pass = kp
                    leaf = cur_i - kp * fold_nodes
                    p = leaf if sg > 0 else n_leaves - 1 - leaf
                else:
                    p = cur_i if sg > 0 else n_leaves - 1 - cur_i
                sp = _tree_flush(p, pow_a, st_lev, st_par, st_k, st_a, sp, arity, vs)
                sp = _tree_insert(0, p, k0, k1, k2, al, st_lev, st_par, st_k, st_a, sp,
                                  arity, vs)
            else:
                pk0 = _q(pk0 + tr * k0, vs)
                pk1 = _q(pk1 + tr * k1, vs)
                pk2 = _q(pk2 + tr * k2, vs)
                tr = _q(tr * al, vs)
                if tr <= ert_t:
                    break
        if tree:
            sp = _tree_flush(n_leaves, pow_a, st_lev, st_par, st_k, st_a, sp, arity, vs)
            if sp > 0:
                if fold_nodes > 0:
                    an = tr
                    pk0 = _q(pk0 + an * st_k[0, 0], vs)
                    pk1 = _q(pk1 + an * st_k[0, 1], vs)
                    pk2 = _q(pk2 + an * st_k[0, 2], vs)
                else:
                    pk0 = st_k[0, 0]
                    pk1 = st_k[0, 1]
                    pk2 = st_k[0, 2]
        out_rgb[r, 0] = pk0
        out_rgb[r, 1] = pk1
        out_rgb[r, 2] = pk2
        out_z[r] = zdepth


# ----------------------------------------------------------------------------- reference

@njit(cache=True, inline="always")
def _pw(xp, fp, v):
    """Piecewise-linear interpolation through (xp, fp), constant beyond the ends."""
    m = xp.shape[0]
    if v <= xp[0]:
        return fp[0]
    if v >= xp[m - 1]:
        return fp[m - 1]
    j = 1
    while xp[j] < v:
        j += 1
    u = (v - xp[j - 1]) / (xp[j] - xp[j - 1])
    return fp[j - 1] + u * (fp[j] - fp[j - 1])


@njit(cache=True, inline="always")
def _vox(vol, nx, ny, nz, x, y, z):
    if x >= 0 and x < nx and y >= 0 and y < ny and z >= 0 and z < nz:
        return float(vol[x, y, z])
    return 0.0


@njit(cache=True)
def _trilinear(vol, nx, ny, nz, px, py, pz):
    """Trilinear value at a point; voxels outside the volume count as 0."""
    fx = math.floor(px)
    fy = math.floor(py)
    fz = math.floor(pz)
    u = px - fx
    v = py - fy
    w = pz - fz
    x = int(fx)
    y = int(fy)
    z = int(fz)
    c00 = _vox(vol, nx, ny, nz, x, y, z) * (1 - u) + _vox(vol, nx, ny, nz, x + 1, y, z) * u
    c10 = _vox(vol, nx, ny, nz, x, y + 1, z) * (1 - u) + _vox(vol, nx, ny, nz, x + 1, y + 1, z) * u
    c01 = _vox(vol, nx, ny, nz, x, y, z + 1) * (1 - u) + _vox(vol, nx, ny, nz, x + 1, y, z + 1) * u
    c11 = (_vox(vol, nx, ny, nz, x, y + 1, z + 1) * (1 - u)
           + _vox(vol, nx, ny, nz, x + 1, y + 1, z + 1) * u)
    c0 = c00 * (1 - v) + c10 * v
    c1 = c01 * (1 - v) + c11 * v
    return c0 * (1 - w) + c1 * w


@njit(cache=True, parallel=True)
def reference_rays(vol, origins, dirs, t0, t1, h_max, delta_d, cxp, cr, cg, cb, oxp, oyp,
                     diff, premult, out_rgb, out_z, out_samples):
    """Float64 ray casting with trilinear interpolation and a uniform step per ray.

    Each ray's interval [t0, t1] inside the box is cut into m = ceil(L / h_max) equal
    steps h = L / m, sampled at their midpoints; a step's transparency is
    (1 - opacity)^h exactly.  Colour and opacity are the control-point functions at
    the interpolated value (no 256-entry table).  The difference model uses
    |f(p) - f(p - Delta-d d)|, the difference over one plane spacing of the machine.
    """
    nx, ny, nz = vol.shape
    n_rays = origins.shape[0]
    n_blocks = (n_rays + BLOCK_RAYS - 1) // BLOCK_RAYS
    for chunk in prange(N_CHUNKS):
        for blk in range(chunk, n_blocks, N_CHUNKS):
            for r in range(blk * BLOCK_RAYS, min(n_rays, (blk + 1) * BLOCK_RAYS)):
                ts = max(t0[r], 0.0)
                length = t1[r] - ts
                out_rgb[r, 0] = 0.0
                out_rgb[r, 1] = 0.0
                out_rgb[r, 2] = 0.0
                out_z[r] = np.inf
                out_samples[r] = 0
                if not length > 0.0:
                    continue
                m = int(math.ceil(length / h_max))
                h = length / m
                ox, oy, oz = origins[r, 0], origins[r, 1], origins[r, 2]
                dx, dy, dz = dirs[r, 0], dirs[r, 1], dirs[r, 2]
                back = delta_d[r]
                p0 = 0.0
                p1 = 0.0
                p2 = 0.0
                tr = 1.0
                for k in range(m):
                    t = ts + (k + 0.5) * h
                    px = ox + t * dx
                    py = oy + t * dy
                    pz = oz + t * dz
                    f = _trilinear(vol, nx, ny, nz, px, py, pz)
                    if diff:
                        g = _trilinear(vol, nx, ny, nz, px - back * dx, py - back * dy,
                                       pz - back * dz)
                        op = _pw(oxp, oyp, abs(f - g))
                    else:
                        op = _pw(oxp, oyp, f)
                    if op <= 0.0 and not premult:
                        continue
                    a = (1.0 - op) ** h
                    fac = h if premult else 1.0 - a
                    p0 += tr * _pw(cxp, cr, f) * fac
                    p1 += tr * _pw(cxp, cg, f) * fac
                    p2 += tr * _pw(cxp, cb, f) * fac
                    if op > 0.0 and out_z[r] == np.inf:
                        out_z[r] = t
                    tr *= a
                out_rgb[r, 0] = p0
                out_rgb[r, 1] = p1
                out_rgb[r, 2] = p2
                out_samples[r] = m
