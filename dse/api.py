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
from .machine.assemble import simulate_event
from .machine.raystream import RayStream
from .machine.dispatch import build_stream, stream_key
from .machine.timing import machine_timing
from .tiers.result import TimingResult
from .geometry.view import SceneGeometry, scene_geometry, standard_scene

__all__ = ["FIDELITIES", "TIERS", "ray_stream", "resolve_geometry", "simulate", "run_tier",
           "MAX_SCREEN_PIXELS", "stream_key", "needs_stream"]

FIDELITIES = ("event", "analytic", "vector", "sampled", "auto")
#: The tiers ``auto`` may choose among (``allow``), cheapest first.
TIERS = ("analytic", "vector", "sampled", "event")
#: Largest screen whose ray stream is built in memory (a 1-byte mask and an
#: 8-byte gap per pixel at most): 2^26 pixels ~ 0.6 GB.
MAX_SCREEN_PIXELS = 1 << 26


def resolve_geometry(cfg: MachineConfig, scene: SceneConfig | None, source: str = "(scene)",
                     base_dir: Path | None = None) -> SceneGeometry:
    """The scene's geometry, or the standard view of an n^3 volume when no scene is given."""
    if scene is None:
        scene, source = standard_scene(cfg.volume.n), "(standard view)"
    return scene_geometry(scene, cfg, source, base_dir)


def needs_stream(cfg: MachineConfig) -> bool:
    """True when the ray counts alone do not describe the frame (per-ray PVM costs of
    the skewed memory, or beams instead of pixels): tiers then need the ray stream."""
    return bool(stream_key(cfg))


def ray_stream(cfg: MachineConfig, geom: SceneGeometry) -> RayStream:
    """The frame's ray stream: which pixels (or beams) the RDP dispatches, in scan order,
    with each ray's PVM cycles when they vary (the skewed memory)."""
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


def simulate(cfg: MachineConfig, scene: SceneConfig | None = None, *, fidelity: str = "event",
             source: str = "(scene)", base_dir: Path | None = None, kernel=None,
             allow: tuple[str, ...] | None = None, seed: int = 0) -> TimingResult:
    """Frame timing of machine ``cfg`` on ``scene`` (standard view when None).

    ``fidelity`` is one of FIDELITIES; ``auto`` picks the cheapest tier exact
    for ``cfg`` among ``allow`` (default: all of TIERS).  ``seed`` drives the
    sampled tier's draw (the same seed gives the same result).
    """
    if fidelity not in FIDELITIES:
        raise InputError(f"must be one of {', '.join(FIDELITIES)}", source="--fidelity",
                         value=fidelity)
    if allow is not None:
        bad = [t for t in allow if t not in TIERS]
        if bad or not allow:
            raise InputError(f"must list one or more of {', '.join(TIERS)}", source="--allow",
                             value=",".join(allow))
    t0 = time.perf_counter()
    geom = resolve_geometry(cfg, scene, source, base_dir)
    stream = ray_stream(cfg, geom)
    timing = machine_timing(cfg)
    result = run_tier(fidelity, timing, stream, kernel=kernel, allow=allow, seed=seed)
    from dataclasses import replace
    return replace(result, wall_s=time.perf_counter() - t0,
                   extra={**result.extra, "scene": geom.name,
                          "volume_dims": list(geom.dims)})


def run_tier(fidelity: str, timing, stream: RayStream, *, kernel=None,
             allow: tuple[str, ...] | None = None, seed: int = 0) -> TimingResult:
    """One tier on a machine timing and a ray stream (no geometry, no files)."""
    from dataclasses import replace

    from .machine.raycost import for_stream
    if timing.per_ray_pvm and stream.pvm_cycles is None and stream.pvm_ps is None \
            and fidelity != "analytic":
        raise ValueError("a skewed memory's or page-mode DRAM's rays cost different memory "
                         "times: build the stream with dse.api.ray_stream (it carries "
                         "RayStream.pvm_cycles or RayStream.pvm_ps)")
    timing = for_stream(timing, stream)
    if fidelity == "auto":
        from .tiers.analytic import cycle_stats
        from .tiers.choose import choose_tier
        tier, why = choose_tier(timing, stream.pixels, stream.dispatched,
                                tuple(allow) if allow else TIERS, cycle_stats(stream))
        result = run_tier(tier, timing, stream, kernel=kernel, seed=seed)
        return replace(result, why=f"{why}; {result.why}" if result.why else why,
                       extra={**result.extra, "requested_fidelity": "auto"})
    if fidelity == "analytic":
        from .tiers.analytic import simulate_analytic
        return simulate_analytic(timing, stream)
    if fidelity == "vector":
        from .tiers.vector import simulate_vector
        return simulate_vector(timing, stream)
    if fidelity == "sampled":
        import numpy as np
        from .tiers.sampled import simulate_sampled
        return simulate_sampled(timing, stream, np.random.default_rng(seed), kernel=kernel)
    return simulate_event(timing, stream, kernel=kernel)
