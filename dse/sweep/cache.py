"""Geometry shared by the points of a sweep (and of a calibration), computed once per
distinct key in a process.

A frame's rays depend on the scene, the screen, culling and the machine's n
(which sizes the standard view and bounds the scene), and on nothing else a
sweep usually varies (memory cycle, VCP latency, pipelining...).  So the
dispatch counts (for the analytic tier) and the ray streams (for tiers that
walk the stream) are cached per ``(scene, width, height, culling, n)``.
Counts are small and kept for every key seen; streams (up to 9 bytes a pixel)
are kept for the most recent few keys.  Nothing here reads a voxel: a scene
whose volume is a file gives only its header's dimensions.

The cache lives in each worker process (and is locked for thread workers), so
with P worker processes a key is computed at most P times.

A scene here is anything with ``key`` (equal only for equal geometry), ``config``
(a SceneConfig, None for the standard view), ``source`` (its name in messages) and
``base_dir`` (the folder relative volume paths are read from, or None): a sweep's
:class:`dse.sweep.spec.SceneEntry` or a calibration's
:class:`dse.config.calibration.SceneRef`.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from pathlib import Path

from ..config.machine import MachineConfig
from ..machine.raystream import RayStream
from ..geometry.view import SceneGeometry

__all__ = ["geometry_key", "counts", "stream", "geometry", "clear", "stats"]

_STREAMS_KEPT = 8
#: Counts and geometries are tiny; past this many distinct keys they are simply dropped.
_SMALL_KEPT = 100_000
_lock = threading.Lock()
_geometry: dict[tuple, SceneGeometry] = {}
_counts: dict[tuple, tuple[int, int]] = {}
_streams: "OrderedDict[tuple, RayStream]" = OrderedDict()
_stats = {"geometry": 0, "counts": 0, "streams": 0}


def _keep_small(table: dict, stat: str, key, value):
    """Store a computed ``value`` in one of the small tables (dropped whole when full)."""
    with _lock:
        _stats[stat] += 1
        if len(table) >= _SMALL_KEPT:
            table.clear()
        table[key] = value
    return value


def geometry_key(scene_entry, cfg: MachineConfig) -> tuple:
    """The key of everything a frame's rays depend on."""
    from ..machine.dispatch import stream_key   # () unless the rays' costs vary
    return (scene_entry.key, cfg.screen.width, cfg.screen.height, cfg.rdp.culling,
            cfg.volume.n) + stream_key(cfg)


def geometry(scene_entry, cfg: MachineConfig) -> SceneGeometry:
    """The scene's camera and volume box for this machine (cached per scene and n)."""
    from ..geometry.view import resolve_geometry
    key = (scene_entry.key, cfg.volume.n)
    with _lock:
        hit = _geometry.get(key)
    if hit is not None:
        return hit
    base = Path(scene_entry.base_dir) if scene_entry.base_dir else None
    return _keep_small(_geometry, "geometry", key,
                       resolve_geometry(cfg, scene_entry.config, scene_entry.source, base))


def counts(scene_entry, cfg: MachineConfig) -> tuple[int, int]:
    """(pixels tested, rays dispatched) of the frame, computed in bounded memory and never
    taken from a cached stream (a beam stream counts beams, not pixels), so the answer does
    not depend on what the process computed before."""
    from ..geometry.raysetup import count_dispatched
    key = geometry_key(scene_entry, cfg)
    with _lock:
        hit = _counts.get(key)
    if hit is not None:
        return hit
    geom = geometry(scene_entry, cfg)
    w, h = cfg.screen.width, cfg.screen.height
    return _keep_small(_counts, "counts", key,
                       (w * h, count_dispatched(geom.camera, w, h, geom.dims, cfg.rdp.culling)))


def stream(scene_entry, cfg: MachineConfig) -> RayStream:
    """The frame's ray stream (which pixels are dispatched, in scan order)."""
    from ..machine.dispatch import ray_stream
    key = geometry_key(scene_entry, cfg)
    with _lock:
        hit = _streams.get(key)
        if hit is not None:
            _streams.move_to_end(key)
            return hit
    s = ray_stream(cfg, geometry(scene_entry, cfg))
    with _lock:
        _stats["streams"] += 1
        _streams[key] = s
        while len(_streams) > _STREAMS_KEPT:
            _streams.popitem(last=False)
    return s


def clear() -> None:
    """Forget everything (tests; a long-lived worker between sweeps)."""
    with _lock:
        _geometry.clear()
        _counts.clear()
        _streams.clear()
        for k in _stats:
            _stats[k] = 0


def stats() -> dict[str, int]:
    """How many geometries, counts and streams this process has computed."""
    with _lock:
        return dict(_stats)
