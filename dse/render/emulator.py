"""The machine image: the datapath of the digest, emulated step by step.

RDP (``dse.geometry.setup_rays``: principal axis, sign, plane-0 entry point and
per-plane increments, culling) -> VMU nodes (one sample on each plane i = 0 ... n-1,
discrete / continuous / literal bilinear; outside or masked voxels read 0) ->
c/alpha LUT (256 entries; the ray's Delta-d table, or exact) -> VCP tree (binary or
``vcp.arity``-ary, over n leaves padded to a full tree with transparent leaves,
children composited near before far) -> SP (optional filters).

Timing-only settings (memory cycle, FIFOs, latencies) never enter here.  The VMU
node count does, in tree order only: the tree has one leaf per node, and a folded VMU
(fewer nodes than planes) composites each pass of ``vmu.nodes`` planes in the tree and
then the passes near to far in the pass accumulator, as the timing model's hardware
does (docs/machine-model.md, "Folded nodes").  ``rdp.culling`` changes the image only when the LUT entry of value 0 is not
exactly transparent: a dispatched ray that misses the volume then composites
n samples of value 0 (as the hardware would), a culled ray is background.

The screen is processed in bands of rows, handed to a thread pool as cores free up (the
compiled loops release the GIL).  The float64 value model runs the fused loop
(``compiled.machine_band_fast``: the RDP set-up of each pixel and the datapath in one
pass); everything else (fixed point, tree order, the difference model, the literal
formula, the approximations) runs the general loop (``compiled.machine_rays``) on the band's set-up arrays.
"""

from __future__ import annotations

import functools
import os
import threading
import time
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..config.machine import MachineConfig
from ..config.scene import SceneConfig
from ..geometry.camera import Camera, camera_from_config
from ..geometry.raysetup import camera_args, screen_rect, setup_rays
from ..machine.timing import vcp_depth
from ..geometry.view import check_volume_fits
from .fixedpoint import quantize, word_scale
from .image import RenderImage
from .masks import apply_masks
from .transfer import (SQRT3, TransferTables, build_transfer, delta_d_level_index,
                       delta_d_level_values)
from .volumes import Volume, machine_banks_flat, stack_flat

__all__ = ["MachineEmulator", "render_machine", "check_fits", "INTERP_CODES"]

INTERP_CODES = {"discrete": 0, "continuous": 1, "bilinear_literal": 2}
#: Rows per band of the screen (a band is one task of the thread pool).
BAND_ROWS = 32
#: Points of the fine Delta-d grid over [1, sqrt 3] used by the exact mode.
FINE_LEVELS = 1025


class _SetupCache:
    """The last frames' RDP set-ups (per band), shared by the machines of one process.

    Machines that differ only in what the datapath does with the rays (sampling model,
    tables, word lengths: a sweep, the image study) see the same rays for the same view,
    so their set-up is computed once.  Keyed by the camera, screen, volume size, culling
    and band; a few frames' worth are kept.
    """

    def __init__(self, frames: int = 2) -> None:
        self._lock = threading.Lock()
        self._items: "OrderedDict[tuple, tuple]" = OrderedDict()
        self._frames = frames

    def get(self, key):
        """The set-up stored under ``key`` (made most recent), or None."""
        with self._lock:
            hit = self._items.get(key)
            if hit is not None:
                self._items.move_to_end(key)
            return hit

    def put(self, key, value) -> None:
        """Store a band's set-up; the oldest go beyond ``frames`` frames' worth of bands."""
        with self._lock:
            self._items[key] = value
            bands_per_frame = max(1, -(-key[8] // BAND_ROWS))
            while len(self._items) > self._frames * bands_per_frame:
                self._items.popitem(last=False)

    def clear(self) -> None:
        """Forget every stored set-up."""
        with self._lock:
            self._items.clear()


_SETUPS = _SetupCache()


def check_fits(dims, cfg: MachineConfig, source: str = "(scene)") -> None:
    """Raise InputError when a volume of ``dims`` is larger than machine ``cfg``'s volume
    memory, or its screen too large to render in this computer's memory (checked before
    anything is allocated); ``source`` names the scene."""
    from .budget import check_image_memory
    check_image_memory(cfg.screen.width, cfg.screen.height, "screen")
    check_volume_fits(dims, cfg.volume.n, source)


#: The renderer's thread pools, one per thread count, kept for the process: starting
#: threads for every frame cost about 2 ms, a tenth of a small frame.
_POOLS: dict = {}
_POOLS_LOCK = threading.Lock()
#: Set in the pools' threads, so that a render from inside one runs serially.
_IN_POOL = threading.local()


def _mark_pool_thread() -> None:
    """Mark the calling thread as one of the renderer's pool threads."""
    _IN_POOL.on = True


def _forget_pools_in_child() -> None:
    """A forked child has none of its parent's threads: it starts pools of its own."""
    global _POOLS_LOCK
    _POOLS.clear()
    _POOLS_LOCK = threading.Lock()


os.register_at_fork(after_in_child=_forget_pools_in_child)


def _pool(threads: int) -> ThreadPoolExecutor:
    """The process's pool of ``threads`` render threads (started on first use)."""
    with _POOLS_LOCK:
        pool = _POOLS.get(threads)
        if pool is None:
            pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="dse-render",
                                      initializer=_mark_pool_thread)
            _POOLS[threads] = pool
        return pool


def _threads() -> int:
    """Threads a render uses by default: one per core, at most 64."""
    return max(1, min(os.cpu_count() or 1, 64))


class MachineEmulator:
    """A machine loaded with a volume and a transfer function, ready to render views.

    Building it does what the SCU does before a frame: apply the masks (mask bits),
    store the three copies of the volume and fill the LUT tables.

    ``composite``: ``"auto"`` (the VCP tree whenever its rounding can matter, i.e. in
    fixed point; near-to-far sequential in float64, where the two agree to rounding),
    ``"tree"`` or ``"sequential"`` (to compare the two).  ``cache_setup``: reuse the RDP
    set-up of a view rendered just before (by any machine; the fused float64 loop sets
    up its own rays and needs none); False times it every frame.  ``loop``: ``"auto"``
    (the fused float64 loop wherever it applies, else the general one) or
    ``"general"`` (always the general loop, to cross-check the fused one).
    """

    def __init__(self, cfg: MachineConfig, scene: SceneConfig, volume: Volume,
                 source: str = "(scene)", composite: str = "auto",
                 threads: int | None = None, cache_setup: bool = True,
                 loop: str = "auto") -> None:
        check_fits(volume.dims, cfg, source)
        if composite not in ("auto", "tree", "sequential"):
            raise ValueError(f"composite must be auto, tree or sequential, not {composite!r}")
        if loop not in ("auto", "general"):
            raise ValueError(f"loop must be auto or general, not {loop!r}")
        self.loop = loop
        self.cfg = cfg
        self.scene = scene
        self.volume = volume
        self.composite = composite
        self.cache_setup = cache_setup
        self.threads = threads if threads is not None else _threads()
        self.data = apply_masks(volume.data, scene.masks)
        self._bank_flat, self._bank_off, self.banks = machine_banks_flat(self.data)
        t = build_transfer(scene.transfer)
        self.tables = t
        with np.errstate(divide="ignore"):
            self.log_t = np.log(t.transparency)          # alpha^d = exp(d log alpha)
        # c_ok[v]: a sample whose alpha' is exactly 1 adds nothing (K = 0 when translucent;
        # when premultiplied only if c(v) = 0).
        self.c_ok = np.ones(256, dtype=bool) if not t.premultiplied else t.zero_color.copy()
        self.null_v = t.null_alpha & self.c_ok
        self._levels = self._level_tables(t)

    @functools.cached_property
    def _fused_args(self) -> tuple:
        """The fused loop's arguments that depend on the machine and scene only (from
        the banks to the exact-mode tables), built at the first fused frame: a machine
        that only runs the general loop never computes its skip grids, content box or
        fine Delta-d grid."""
        from .leap import bank_skip_grids, content_box, sample_bounds

        cfg, t = self.cfg, self.tables
        interp = cfg.vmu.interpolation
        bounds = sample_bounds(self.data, interp)        # shared by both, computed once
        skip_flat, skip_off, self._skips = stack_flat(
            bank_skip_grids(self.data, interp, self.null_v, bounds))
        # Fine grid of Delta-d for the exact mode (see compiled.machine_band_fast).
        fine_dd = np.linspace(1.0, SQRT3, FINE_LEVELS)
        fine_a = np.ascontiguousarray(t.transparency[None, :] ** fine_dd[:, None])
        log_t0 = np.where(t.transparency > 0, self.log_t, 0.0)
        n_levels = self._levels[0]
        return (self._bank_flat, self._bank_off, skip_flat, skip_off,
                np.asarray(self.volume.dims, dtype=np.int64), cfg.volume.n,
                INTERP_CODES[cfg.vmu.interpolation], t.premultiplied,
                np.ascontiguousarray(t.color.T), self.null_v, t.zero_is_null,
                content_box(self.data, interp, self.null_v, t.zero_is_null, bounds),
                0 if n_levels is None else n_levels, self._levels[1], self._levels[4],
                fine_dd, fine_a, log_t0)

    @property
    def skips(self) -> tuple:
        """The skip grids of the fused loop's exact leaps, one per bank
        (``leap.bank_skip_grids``)."""
        self._fused_args                      # builds them
        return self._skips

    def _level_tables(self, t: TransferTables):
        """The Delta-d tables of ``t``: (levels or None in exact mode, each table's Delta-d,
        its alpha', its K and alpha' as LUT words); one-entry placeholders in exact mode."""
        lut = self.cfg.lut
        if lut.delta_d_levels == "exact":
            return None, np.ones(1), np.ones((1, 256)), np.zeros((1, 256, 3)), np.ones((1, 256))
        dd = delta_d_level_values(int(lut.delta_d_levels))
        lev_a = t.transparency[None, :] ** dd[:, None]
        fac = dd[:, None] if t.premultiplied else 1.0 - lev_a
        lev_kq = quantize(t.color[None, :, :] * fac[:, :, None], lut.output_bits)
        lev_aq = quantize(lev_a, lut.output_bits)
        return (int(lut.delta_d_levels), dd, np.ascontiguousarray(lev_a),
                np.ascontiguousarray(lev_kq), np.ascontiguousarray(lev_aq))

    def tree_order(self) -> bool:
        """Whether rays are composited in the VCP's tree order (else near to far in sequence).

        Early ray termination and empty-space skipping are sequential by nature.
        """
        opts = self.scene.render
        if opts.early_ray_termination is not None or opts.empty_space_skipping is not None:
            return False
        if self.composite == "sequential":
            return False
        return self.composite == "tree" or self.cfg.vcp.datapath_bits is not None

    def _fast(self, tree: bool) -> bool:
        """Whether the fused float64 loop applies (value model, near to far, no rounding)."""
        cfg, opts = self.cfg, self.scene.render
        return (self.loop == "auto" and not tree and not self.tables.difference
                and cfg.rdp.setup_bits is None
                and cfg.lut.output_bits is None and cfg.vcp.datapath_bits is None
                and opts.early_ray_termination is None and opts.empty_space_skipping is None
                and cfg.vmu.interpolation != "bilinear_literal")

    def _prepare(self, cam: Camera, rows: slice, tree: bool):
        """The RDP set-up of one band of screen rows (``rows``) of ``cam``'s view, as the
        general loop's arguments: (pixels, the loop, its arguments, its outputs (RGB, Z,
        samples per ray), the set-up's wall time).  ``tree``: composite in tree order."""
        from .compiled import machine_rays

        cfg, t = self.cfg, self.tables
        w, h = cfg.screen.width, cfg.screen.height
        t0 = time.perf_counter()
        key = (cam.eye.tobytes(), cam.f.tobytes(), cam.r.tobytes(), cam.u.tobytes(),
               cam.tan_half_fov, cam.parallel, cam.parallel_scale, w, h, self.volume.dims,
               cfg.rdp.culling, rows.start, rows.stop, cfg.rdp.setup_bits)
        rays = _SETUPS.get(key) if self.cache_setup else None
        fixed_levels = None
        if cfg.rdp.setup_bits is not None:
            rays, fixed_levels = _fixed_rays(cam, w, h, self.volume.dims, cfg, rows)
        elif rays is None:
            rs = setup_rays(cam, w, h, self.volume.dims, cfg.rdp.culling, rows)
            idx = np.arange(len(rs))
            ax = rs.axis.astype(np.intp)
            rays = (rs.pixel, np.ascontiguousarray(rs.axis), np.ascontiguousarray(rs.sign),
                    np.ascontiguousarray(rs.origin[idx, ax]),
                    np.ascontiguousarray(rs.direction[idx, ax]),
                    np.ascontiguousarray(rs.entry), np.ascontiguousarray(rs.step),
                    np.ascontiguousarray(rs.delta_d))
            if self.cache_setup:
                _SETUPS.put(key, rays)
        pixel = rays[0]
        n_rays = len(pixel)
        n_levels, lev_dd, lev_a, lev_kq, lev_aq = self._levels
        level = (np.full(n_rays, -1, dtype=np.int64) if n_levels is None
                 else fixed_levels if fixed_levels is not None
                 else delta_d_level_index(rays[7], n_levels))
        n = cfg.volume.n
        arity = cfg.vcp.arity
        # The tree has one leaf per VMU node; a folded VMU (fewer nodes than planes)
        # composites pass by pass, then accumulates the passes (docs/machine-model.md).
        nodes = cfg.vmu_nodes
        depth = vcp_depth(nodes, arity)
        pow_a = np.array([arity ** k for k in range(depth + 2)], dtype=np.int64)
        opts = self.scene.render
        ert, ess = opts.early_ray_termination, opts.empty_space_skipping
        out = (np.zeros((n_rays, 3)), np.full(n_rays, np.inf), np.zeros(n_rays, dtype=np.int64))
        dims = np.asarray(self.volume.dims, dtype=np.int64)
        rays = (*rays[1:], level)
        interp = INTERP_CODES[cfg.vmu.interpolation]
        args = (self.banks[0], self.banks[1], self.banks[2], dims, n, *rays, interp,
                t.difference, t.premultiplied, t.color, self.log_t, t.null_alpha,
                self.c_ok, t.zero_is_null, lev_dd, lev_a, lev_kq, lev_aq,
                word_scale(cfg.lut.output_bits), word_scale(cfg.vcp.datapath_bits),
                arity, arity ** depth, pow_a, tree,
                (1.0 - ert) if ert is not None else -1.0,
                float(ess) if ess is not None else 0.0, *out, nodes if nodes < n else 0)
        return pixel, machine_rays, args, out, time.perf_counter() - t0

    @staticmethod
    def _run(prepared):
        """The datapath of one band ``prepared`` by :meth:`_prepare` (the loop releases the
        GIL): (pixels, RGB, Z, samples, the set-up's wall time)."""
        pixel, loop, args, out, setup_s = prepared
        loop(*args)
        return pixel, out[0], out[1], int(out[2].sum()), setup_s

    def _fast_band(self, cam: Camera, rows: slice, out, rect=None) -> int:
        """RDP set-up and datapath of one band of rows by the fused float64 loop, written
        into the whole-screen outputs ``out``; returns the rays dispatched (releases the GIL)."""
        from .compiled import machine_band_fast

        w, h = self.cfg.screen.width, self.cfg.screen.height
        if rect is None:
            rect = screen_rect(cam, w, h, self.volume.dims)
        return machine_band_fast(
            w, h, rows.start, rows.stop, *camera_args(cam),
            np.asarray(self.volume.dims, dtype=np.float64) - 1.0, self.cfg.rdp.culling, rect,
            *self._fused_args, *out)

    def warm_up(self) -> None:
        """Load (or compile) the compiled loop this machine uses, so that a timed frame does
        not: one row of the screen rendered and thrown away."""
        cam = camera_from_config(self.scene.camera)
        tree = self.tree_order()
        if self._fast(tree):
            w, h = self.cfg.screen.width, self.cfg.screen.height
            self._fast_band(cam, slice(0, 1), _frame_outputs(w * h))
        else:
            self._run(self._prepare(cam, slice(0, 1), tree))

    def _bands(self, task, h: int, rows: int) -> list:
        """``task(band)`` for every band of ``rows`` screen rows, spread over the threads."""
        bands = [slice(q, min(q + rows, h)) for q in range(0, h, rows)]
        if self.threads > 1 and len(bands) > 1 and not getattr(_IN_POOL, "on", False):
            # Each task sets up its band and runs its datapath (both loops release the
            # GIL), so every core stays busy; the pool hands out bands as cores free up.
            return list(_pool(self.threads).map(task, bands))
        return [task(b) for b in bands]

    def render(self, camera: Camera | None = None) -> RenderImage:
        """The machine's image of the scene (or of ``camera``, for the same volume)."""
        from .sp import apply_screen_filters

        t_start = time.perf_counter()
        cfg = self.cfg
        cam = camera if camera is not None else camera_from_config(self.scene.camera)
        w, h = cfg.screen.width, cfg.screen.height
        tree = self.tree_order()
        fused = self._fast(tree)
        if fused:
            self._fused_args                  # built here, before the threads start
            out = _frame_outputs(w * h)
            rect = screen_rect(cam, w, h, self.volume.dims)
            n_rays = sum(self._bands(lambda b: self._fast_band(cam, b, out, rect), h,
                                     BAND_ROWS))
            rgb, z = out[0], out[1]
            samples = int(out[2].sum())
        else:
            parts = self._bands(lambda b: self._run(self._prepare(cam, b, tree)), h, BAND_ROWS)
            rgb = np.zeros((h * w, 3))
            z = np.full(h * w, np.inf)
            for pixel, out_rgb, out_z, _, _ in parts:
                rgb[pixel] = out_rgb
                z[pixel] = out_z
            n_rays = sum(len(p[0]) for p in parts)
            samples = sum(p[3] for p in parts)
        rgb = rgb.reshape(h, w, 3)
        z = z.reshape(h, w)
        rgb = apply_screen_filters(rgb, z, cam, self.scene.sp)
        wall = time.perf_counter() - t_start
        depth = vcp_depth(cfg.vmu_nodes, cfg.vcp.arity)
        folded = cfg.vmu_nodes < cfg.volume.n
        return RenderImage(
            rgb=rgb, z=z, renderer="machine", rays_dispatched=n_rays,
            samples=samples, wall_s=wall,
            info={"machine_samples": n_rays * cfg.volume.n,
                  "interpolation": cfg.vmu.interpolation,
                  "delta_d_levels": cfg.lut.delta_d_levels, "lut_bits": cfg.lut.output_bits,
                  "vcp_bits": cfg.vcp.datapath_bits, "threads": self.threads,
                  "loop": "fused float64" if fused else "general",
                  "compositing": ((f"tree (arity {cfg.vcp.arity}, {depth} levels)"
                                   + (f", {-(-cfg.volume.n // cfg.vmu_nodes)} passes "
                                      "accumulated near to far" if folded else ""))
                                  if tree else "sequential near to far")})


def _fixed_rays(cam: Camera, w: int, h: int, dims, cfg: MachineConfig, rows: slice):
    """The fixed-point RDP's rays of a band (``rdp.setup_bits``), as the general loop's
    set-up arrays: every entry and step is a multiple of 2^-F, which the loop's float64
    sampling (entry + i step, floor(c + 0.5), the bilinear lerps) handles exactly.  Also
    the rays' Delta-d tables from the integer comparison (or None in exact mode)."""
    from ..geometry.rdpfixed import fixed_camera, fixed_setup

    fr = fixed_setup(fixed_camera(cam, w, h, cfg.rdp.setup_bits), dims, rows,
                     cfg.rdp.culling)
    k = np.flatnonzero(fr.hit)
    scale = float(1 << fr.bits)
    ax = fr.axis[k]
    d = fr.d[k].astype(np.float64)
    d_a = d[np.arange(k.size), ax] / np.linalg.norm(d, axis=1)   # unit direction (Z only)
    dd = np.sqrt(fr.dd2[k].astype(np.float64)) / scale
    rays = (fr.pixel[k], np.ascontiguousarray(ax.astype(np.int8)),
            np.ascontiguousarray(fr.sign[k].astype(np.int8)),
            np.ascontiguousarray(fr.o[k, ax] / scale), np.ascontiguousarray(d_a),
            np.ascontiguousarray(fr.entry[k] / scale), np.ascontiguousarray(fr.step[k] / scale),
            np.ascontiguousarray(dd))
    lv = cfg.lut.delta_d_levels
    levels = None if lv == "exact" else fr.level(int(lv))[k]
    return rays, levels


def _frame_outputs(pixels: int):
    """Whole-screen outputs of the fused loop: RGB (P, 3), Z (P,), samples (P,)."""
    return np.empty((pixels, 3)), np.empty(pixels), np.empty(pixels, dtype=np.int64)


def render_machine(cfg: MachineConfig, scene: SceneConfig, volume: Volume,
                   camera: Camera | None = None, source: str = "(scene)",
                   composite: str = "auto") -> RenderImage:
    """One frame (a RenderImage) of machine ``cfg`` on ``scene`` with ``volume``'s voxels,
    through ``camera`` (the scene's by default); ``composite`` as for
    :class:`MachineEmulator`."""
    return MachineEmulator(cfg, scene, volume, source, composite).render(camera)
