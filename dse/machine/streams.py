"""The frame's ray stream for a machine: which rays, in what order, at what PVM cost.

Three cases (docs/variants.md):

* pixels, triplicated memory (the paper): one ray per screen pixel that meets the
  volume, every ray the same cost (``RayStream.pvm_cycles`` is None);
* pixels, skewed memory: the same rays, each with the memory cycles of its busiest
  module (``dse.machine.skew``), from the RDP's own set-up of every ray;
* beams (``rdp.dispatch: beams``, object order as in Cube-4 and VolumePro): one beam
  per voxel column of the scene's volume along the principal axis of the view
  direction (ties to the lower axis), in row-major order over the base plane (the
  second in-plane axis slowest); every beam is dispatched, and on a skewed memory
  each costs its busiest module's voxels (ceil(extent / modules) for a whole beam).

Nothing here reads a voxel.  The skewed memory's costs take one compiled pass
over the rays' samples (about 0.4 s for a 512 x 512 frame of 512-plane rays).
"""

from __future__ import annotations

import numpy as np

from ..config.machine import MachineConfig
from ..geometry.camera import Camera
from ..geometry.raysetup import IN_PLANE_AXES, principal_axis, screen_mask, setup_rays
from .raystream import RayStream, full_stream, stream_from_mask, stream_from_positions
from .skew import beam_cycles, setup_cycles

__all__ = ["build_stream", "stream_key", "beam_axis", "CHUNK_PIXELS"]

#: Pixels per band of rows when setting up rays for the skewed memory (bounds memory).
CHUNK_PIXELS = 1 << 18


def stream_key(cfg: MachineConfig) -> tuple:
    """What a frame's stream depends on beyond (scene, screen, culling, n): () for the
    paper's machine, so its streams are shared with every timing-only variant."""
    key: tuple = ()
    if cfg.rdp.dispatch != "pixels":
        key += (("dispatch", cfg.rdp.dispatch),)
    if cfg.rdp.setup_bits is not None:
        key += (("setup_bits", cfg.rdp.setup_bits),)
    if cfg.memory.organisation == "skewed":
        interp = "discrete" if cfg.rdp.dispatch == "beams" else (
            "discrete" if cfg.vmu.interpolation == "discrete" else "continuous")
        key += (("skewed", cfg.vmu_nodes, interp,
                 bool(cfg.vmu.split_banks) and interp != "discrete"),)
    return key


def beam_axis(camera: Camera) -> int:
    """The principal axis of the view direction: the axis beams run along."""
    return int(principal_axis(np.asarray(camera.f, dtype=np.float64)[None, :])[0])


def _beam_stream(cfg: MachineConfig, camera: Camera, dims) -> RayStream:
    a = beam_axis(camera)
    b_ax, c_ax = IN_PLANE_AXES[a]
    nb, nc = int(dims[b_ax]), int(dims[c_ax])
    count = nb * nc
    if cfg.memory.organisation != "skewed":
        return full_stream(count)
    # Every beam spans the whole extent along the axis (closed form of the count).
    cycles = np.full(count, beam_cycles(min(int(dims[a]), cfg.volume.n), cfg.vmu_nodes),
                     dtype=np.int64)
    return full_stream(count, cycles)


def _skewed_pixel_stream(cfg: MachineConfig, camera: Camera, dims) -> RayStream:
    w, h = cfg.screen.width, cfg.screen.height
    rows = max(1, CHUNK_PIXELS // max(w, 1))
    pos, cyc = [], []
    for q0 in range(0, h, rows):
        band = slice(q0, min(h, q0 + rows))
        rs = setup_rays(camera, w, h, dims, cfg.rdp.culling, band)
        pos.append(rs.pixel)
        cyc.append(setup_cycles(rs, dims, cfg.volume.n, cfg.vmu_nodes, cfg.vmu.interpolation,
                                cfg.vmu.split_banks))
    return stream_from_positions(np.concatenate(pos), w * h, np.concatenate(cyc))


def build_stream(cfg: MachineConfig, camera: Camera, dims) -> RayStream:
    """The ray stream of machine ``cfg`` viewing a volume of ``dims`` with ``camera``."""
    if cfg.rdp.dispatch == "beams":
        return _beam_stream(cfg, camera, dims)
    if cfg.memory.organisation == "skewed":
        return _skewed_pixel_stream(cfg, camera, dims)
    w, h = cfg.screen.width, cfg.screen.height
    if not cfg.rdp.culling:
        return full_stream(w * h)
    if cfg.rdp.setup_bits is not None:
        # The fixed-point RDP's box test (dse.geometry.rdpfixed): the rays the RTL sends.
        from ..geometry.rdpfixed import fixed_mask
        return stream_from_mask(fixed_mask(camera, w, h, dims, cfg.rdp.setup_bits))
    return stream_from_mask(screen_mask(camera, w, h, dims, True))
