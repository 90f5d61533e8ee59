"""The library's front door: a timing question from configs to a result.

    config -> rays (geometry) -> frame time (a tier)

Nothing here opens a file except through ``dse.io`` when a scene names a
volume file (and then only its header).
"""

from __future__ import annotations

import time
from pathlib import Path

from .config.machine import MachineConfig
from .config.scene import SceneConfig
from .errors import InputError
from .geometry.raysetup import dispatch_mask
from .machine.assemble import simulate_event
from .machine.raystream import RayStream, full_stream, stream_from_mask
from .machine.timing import machine_timing
from .result import TimingResult
from .scenes import SceneGeometry, scene_geometry, standard_scene

__all__ = ["FIDELITIES", "ray_stream", "resolve_geometry", "simulate", "MAX_SCREEN_PIXELS"]

FIDELITIES = ("event", "analytic")
#: Largest screen whose ray stream is built in memory (a 1-byte mask and an
#: 8-byte gap per pixel at most): 2^26 pixels ~ 0.6 GB.
MAX_SCREEN_PIXELS = 1 << 26


def resolve_geometry(cfg: MachineConfig, scene: SceneConfig | None, source: str = "(scene)",
                     base_dir: Path | None = None) -> SceneGeometry:
    """The scene's geometry, or the standard view of an n^3 volume when no scene is given."""
    if scene is None:
        scene, source = standard_scene(cfg.volume.n), "(standard view)"
    return scene_geometry(scene, cfg, source, base_dir)


def ray_stream(cfg: MachineConfig, geom: SceneGeometry) -> RayStream:
    """The frame's ray stream: which pixels the RDP dispatches, in scan order."""
    w, h = cfg.screen.width, cfg.screen.height
    pixels = w * h
    if pixels > MAX_SCREEN_PIXELS:
        raise InputError(f"a {w}x{h} screen has {pixels:,} pixels; building its ray stream "
                         f"needs about {pixels * 9 / 2**30:.1f} GiB, more than the "
                         f"{MAX_SCREEN_PIXELS:,}-pixel limit", source="screen",
                         key="screen.width", value=w)
    if not cfg.rdp.culling:
        return full_stream(pixels)
    return stream_from_mask(dispatch_mask(geom.camera, w, h, geom.dims, True))


def simulate(cfg: MachineConfig, scene: SceneConfig | None = None, *, fidelity: str = "event",
             source: str = "(scene)", base_dir: Path | None = None, kernel=None) -> TimingResult:
    """Frame timing of machine ``cfg`` on ``scene`` (standard view when None)."""
    if fidelity not in FIDELITIES:
        raise InputError(f"must be one of {', '.join(FIDELITIES)}", source="--fidelity",
                         value=fidelity)
    t0 = time.perf_counter()
    geom = resolve_geometry(cfg, scene, source, base_dir)
    stream = ray_stream(cfg, geom)
    timing = machine_timing(cfg)
    if fidelity == "analytic":
        from .tiers.analytic import simulate_analytic
        result = simulate_analytic(timing, stream)
    else:
        result = simulate_event(timing, stream, kernel=kernel)
    from dataclasses import replace
    return replace(result, wall_s=time.perf_counter() - t0,
                   extra={**result.extra, "scene": geom.name,
                          "volume_dims": list(geom.dims)})
