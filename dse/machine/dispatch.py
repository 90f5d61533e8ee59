"""The frame's ray stream for a machine: which rays, in what order, at what PVM cost.

Three cases (docs/variants.md):

* pixels, triplicated memory (the paper): one ray per screen pixel that meets the
  volume, every ray the same cost (``RayStream.pvm_cycles`` is None);
* pixels, skewed memory: the same rays, each with the memory cycles of its busiest
  module (``dse.machine.skew``), from the RDP's own set-up of every ray, and its bank
  reads (``RayStream.reads``);
* pixels, page-mode DRAM (``memory.kind: page_dram``): the same rays, each with its
  time in ps (``RayStream.pvm_ps``, ``dse.machine.pagedram``), costed in scan order,
  and its bank reads;
* beams (``rdp.dispatch: beams``, object order as in Cube-4 and VolumePro): one beam
  per voxel column of the scene's volume along the principal axis of the view
  direction (ties to the lower axis), in row-major order over the base plane (the
  second in-plane axis slowest); every beam is dispatched, and on a skewed memory
  each costs its busiest module's voxels (ceil(extent / modules) for a whole beam).

The rays come in the RDP's scan order (``rdp.order``, ``dse.machine.scanorder``), with
the scan positions of its scanline segments (``RayStream.span_starts``) when it culls.
Nothing here reads a voxel.  The skewed memory's costs take one compiled pass
over the rays' samples (about 0.4 s for a 512 x 512 frame of 512-plane rays).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..config.machine import MachineConfig
from ..errors import InputError
from ..geometry.camera import Camera
from ..geometry.raysetup import IN_PLANE_AXES, principal_axis, screen_mask, setup_rays
from ..geometry.view import SceneGeometry
from .raystream import RayStream, full_stream, stream_from_positions
from .scanorder import scan_positions, segment_starts
from .skew import beam_cycles, setup_cycles
from .tree import passes

__all__ = ["ray_stream", "build_stream", "stream_key", "needs_stream", "beam_axis",
           "MAX_SCREEN_PIXELS", "CHUNK_PIXELS"]

#: Pixels per band of rows when setting up rays for the skewed memory (bounds memory).
CHUNK_PIXELS = 1 << 18
#: Largest screen whose ray stream is built in memory (a 1-byte mask and an
#: 8-byte gap per pixel at most): 2^26 pixels ~ 0.6 GB.
MAX_SCREEN_PIXELS = 1 << 26


def ray_stream(cfg: MachineConfig, geom: SceneGeometry) -> RayStream:
    """The frame's ray stream of machine ``cfg`` on the scene ``geom``
    (:func:`dse.geometry.view.resolve_geometry`): which pixels (or beams) the RDP
    dispatches, in scan order, with each ray's PVM cost when it varies.  A screen or a
    beam count above MAX_SCREEN_PIXELS is an InputError (the stream would not fit in
    memory)."""
    w, h = cfg.screen.width, cfg.screen.height
    pixels = w * h
    if cfg.rdp.dispatch == "beams":
        a = geom.dims
        beams = max(a[0] * a[1], a[0] * a[2], a[1] * a[2])
        if beams > MAX_SCREEN_PIXELS:
            raise InputError(f"a {a[0]}x{a[1]}x{a[2]} volume in beam order has up to "
                             f"{beams:,} beams, more than the {MAX_SCREEN_PIXELS:,}-beam "
                             "limit of an in-memory ray stream", source="volume",
                             key="rdp.dispatch", value="beams",
                             fix="use a smaller volume, or rdp.dispatch: pixels")
        pixels = 0
    if pixels > MAX_SCREEN_PIXELS:
        raise InputError(f"a {w}x{h} screen has {pixels:,} pixels; building its ray stream "
                         f"needs about {pixels * 9 / 2**30:.1f} GiB, more than the "
                         f"{MAX_SCREEN_PIXELS:,}-pixel limit", source="screen",
                         key="screen.width", value=w)
    return build_stream(cfg, geom.camera, geom.dims)


def stream_key(cfg: MachineConfig) -> tuple:
    """What a frame's stream depends on beyond (scene, screen, culling, n): () for the
    paper's machine, so its streams are shared with every timing-only variant."""
    key: tuple = ()
    if cfg.rdp.dispatch != "pixels":
        # (beams: their passes, ceil(extent / nodes), depend on the node count)
        key += (("dispatch", cfg.rdp.dispatch, cfg.vmu_nodes),)
    if cfg.rdp.setup_bits is not None:
        key += (("setup_bits", cfg.rdp.setup_bits),)
    if cfg.memory.organisation == "skewed":
        interp = "discrete" if cfg.rdp.dispatch == "beams" else (
            "discrete" if cfg.vmu.interpolation == "discrete" else "continuous")
        key += (("skewed", cfg.vmu_nodes, interp,
                 bool(cfg.vmu.split_banks) and interp != "discrete"),)
    if cfg.rdp.order != "scanline":
        key += (("order", cfg.rdp.order, cfg.rdp.tile_px),)
    m = cfg.memory
    if m.kind == "page_dram":
        key += (("page_dram", cfg.vmu_nodes, cfg.vmu.interpolation != "discrete",
                 m.row_voxels, m.page_hit_ns, m.cycle_ns),)
    return key


def needs_stream(cfg: MachineConfig) -> bool:
    """True when the ray counts alone do not describe the frame (per-ray PVM costs of
    the skewed memory or page-mode DRAM, beams, another scan order): even the analytic
    tier then needs the ray stream."""
    return bool(stream_key(cfg))


def beam_axis(camera: Camera) -> int:
    """The principal axis of the view direction: the axis beams run along."""
    return int(principal_axis(np.asarray(camera.f, dtype=np.float64)[None, :])[0])


def _beam_stream(cfg: MachineConfig, camera: Camera, dims) -> RayStream:
    a = beam_axis(camera)
    b_ax, c_ax = IN_PLANE_AXES[a]
    nb, nc = int(dims[b_ax]), int(dims[c_ax])
    count = nb * nc
    # Every beam spans the volume's whole extent along the axis (at most the machine's n):
    # ceil(extent / nodes) passes through the memory, the LUT and the VCP, fewer than the
    # machine's ceil(n / nodes) when the volume is smaller than the machine.
    extent = min(int(dims[a]), cfg.volume.n)
    p = passes(extent, cfg.vmu_nodes)
    p = None if p == passes(cfg.volume.n, cfg.vmu_nodes) else p
    if cfg.memory.organisation != "skewed":
        return full_stream(count, passes=p)
    # On a skewed memory its voxels are spread over the modules (closed form of the count).
    cycles = np.full(count, beam_cycles(extent, cfg.vmu_nodes), dtype=np.int64)
    return full_stream(count, cycles, passes=p)


def _skewed_rays(cfg: MachineConfig, camera: Camera, dims) -> tuple:
    """(row-major pixel of each dispatched ray, its skewed-memory cycles, its bank reads)."""
    w, h = cfg.screen.width, cfg.screen.height
    rows = max(1, CHUNK_PIXELS // max(w, 1))
    pos, cyc, reads = [], [], []
    for q0 in range(0, h, rows):
        band = slice(q0, min(h, q0 + rows))
        rs = setup_rays(camera, w, h, dims, cfg.rdp.culling, band)
        pos.append(rs.pixel)
        reads.append(np.empty(len(rs), dtype=np.int64))
        cyc.append(setup_cycles(rs, dims, cfg.volume.n, cfg.vmu_nodes, cfg.vmu.interpolation,
                                cfg.vmu.split_banks, reads=reads[-1]))
    return np.concatenate(pos), np.concatenate(cyc), np.concatenate(reads)


def _page_dram_rays(cfg: MachineConfig, camera: Camera, dims) -> tuple:
    """(scan position of each dispatched ray, in scan order; its page-mode DRAM time; its
    bank reads)."""
    from .pagedram import page_dram_ray_ps
    from .timing import ns_to_ps
    w, h = cfg.screen.width, cfg.screen.height
    rs = setup_rays(camera, w, h, dims, cfg.rdp.culling)
    scan = scan_positions(rs.pixel, w, h, cfg.rdp.order, cfg.rdp.tile_px)
    order = np.argsort(scan, kind="stable")
    rs = dataclasses.replace(rs, **{f: getattr(rs, f)[order] for f in _SETUP_ARRAYS})
    m = cfg.memory
    reads = np.empty(len(rs), dtype=np.int64)
    ps = page_dram_ray_ps(rs, dims, cfg.volume.n, cfg.vmu_nodes, cfg.vmu.interpolation,
                          m.row_voxels, ns_to_ps(m.page_hit_ns), ns_to_ps(m.cycle_ns), reads)
    return scan[order], ps, reads


_SETUP_ARRAYS = ("pixel", "origin", "direction", "axis", "sign", "entry", "step", "delta_d",
                 "t_near", "t_far")


def build_stream(cfg: MachineConfig, camera: Camera, dims) -> RayStream:
    """The ray stream of machine ``cfg`` viewing a volume of ``dims`` with ``camera``
    (no size check: :func:`ray_stream` is the entry point)."""
    if cfg.rdp.dispatch == "beams":
        return _beam_stream(cfg, camera, dims)
    w, h = cfg.screen.width, cfg.screen.height
    r = cfg.rdp
    spans = segment_starts(w, h, r.order, r.tile_px) if r.culling else None
    cyc = reads = None
    if cfg.memory.kind == "page_dram":
        pos, pps, reads = _page_dram_rays(cfg, camera, dims)
        return stream_from_positions(pos, w * h, None, 0, spans, pps, reads)
    if cfg.memory.organisation == "skewed":
        pix, cyc, reads = _skewed_rays(cfg, camera, dims)
    elif not r.culling:
        pix = np.arange(w * h, dtype=np.int64)
    elif r.setup_bits is not None:
        # The fixed-point RDP's box test (dse.geometry.rdpfixed): the rays the RTL sends.
        from ..geometry.rdpfixed import fixed_mask
        pix = np.flatnonzero(fixed_mask(camera, w, h, dims, r.setup_bits).reshape(-1))
    else:
        pix = np.flatnonzero(screen_mask(camera, w, h, dims, True).reshape(-1))
    pos = scan_positions(pix, w, h, r.order, r.tile_px)
    if r.order != "scanline":
        order = np.argsort(pos, kind="stable")
        pos = pos[order]
        cyc = None if cyc is None else cyc[order]
        reads = None if reads is None else reads[order]
    return stream_from_positions(pos, w * h, cyc, 0, spans, None, reads)
