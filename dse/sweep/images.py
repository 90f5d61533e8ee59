"""Image outputs of a sweep, through the renderer when this installation has one.

The sweep does not render.  For ``outputs: [image]`` or ``[image_error]`` it
calls the renderer's sweep entry point, which ``dse.render`` provides::

    dse.render.image_metrics(cfg, scene, *, base_dir, outputs) -> Mapping[str, value]

(``cfg`` a MachineConfig, ``scene`` a SceneConfig or None for the standard
view, ``base_dir`` the scene file's folder, ``outputs`` the wanted outputs;
the values are numbers or strings, their names carry units, e.g.
``psnr_db``).  When ``dse.render`` is missing, or lacks that function, a
sweep asking for images is refused when it is validated.

Images depend only on the image-affecting part of a config, so metrics are
cached per (scene, config without its timing-only keys): points that differ
only in timing share one rendering.  ``dse.render.TIMING_ONLY_KEYS``, when it
exists, overrides the list below.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import threading
from collections import OrderedDict
from typing import Optional

__all__ = ["ENTRY_POINT", "TIMING_ONLY_KEYS", "renderer_problem", "image_metrics", "image_key",
           "clear"]

ENTRY_POINT = "image_metrics"
#: Config keys that change timing but never the image (dotted; a section name covers it all).
TIMING_ONLY_KEYS = ("memory.cycle_ns", "memory.copies", "memory.access_ns", "memory.kind",
                    "memory.row_voxels", "memory.page_hit_ns", "vmu.split_banks", "rdp.culling",
                    "rdp.pixel_test_ns", "rdp.ray_setup_ns", "rdp.cull_mode",
                    "rdp.span_setup_ns", "rdp.order", "rdp.tile_px",
                    "lut.latency_ns", "lut.pipeline_stages", "vcp.node_latency_ns",
                    "vcp.node_pipeline_stages", "sp.pixel_ns", "fifo", "host", "name",
                    "description")
_CACHE_SIZE = 256
_cache: "OrderedDict[tuple, dict]" = OrderedDict()
_lock = threading.Lock()
#: How many renderings this process has asked for (tests read it).
RENDER_CALLS = 0


def _renderer():
    if importlib.util.find_spec("dse.render") is None:
        return None
    return importlib.import_module("dse.render")


def renderer_problem() -> Optional[str]:
    """Why image outputs cannot run here, or None when they can."""
    try:
        mod = _renderer()
    except ImportError as exc:   # present but broken: say so rather than crash
        return f"dse.render cannot be imported ({exc})"
    if mod is None:
        return "this installation has no renderer (dse.render)"
    if not callable(getattr(mod, ENTRY_POINT, None)):
        return f"dse.render has no sweep entry point {ENTRY_POINT}(cfg, scene, base_dir=..., " \
               "outputs=...)"
    return None


def _timing_only() -> tuple[str, ...]:
    mod = _renderer()
    return tuple(getattr(mod, "TIMING_ONLY_KEYS", TIMING_ONLY_KEYS))


def image_key(config: dict, scene_key: str, timing_only: tuple[str, ...]) -> str:
    """Cache key: the scene and the config with its timing-only keys removed."""
    cfg = json.loads(json.dumps(config))
    for key in timing_only:
        parts = key.split(".")
        node = cfg
        for part in parts[:-1]:
            node = node.get(part, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(parts[-1], None)
    return scene_key + ":" + json.dumps(cfg, sort_keys=True, separators=(",", ":"))


def image_metrics(cfg, config: dict, scene_entry, outputs: tuple[str, ...]) -> dict:
    """The renderer's metrics for one point, shared by points with the same image."""
    global RENDER_CALLS
    from pathlib import Path
    mod = _renderer()
    key = (image_key(config, scene_entry.key, _timing_only()), tuple(sorted(outputs)))
    with _lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return dict(hit)
    base_dir = Path(scene_entry.base_dir) if scene_entry.base_dir else None
    metrics = dict(getattr(mod, ENTRY_POINT)(cfg, scene_entry.config, base_dir=base_dir,
                                             outputs=tuple(outputs)))
    with _lock:
        RENDER_CALLS += 1
        _cache[key] = metrics
        while len(_cache) > _CACHE_SIZE:
            _cache.popitem(last=False)
    return dict(metrics)


def clear() -> None:
    """Forget cached image metrics (tests; a long-lived worker between sweeps)."""
    global RENDER_CALLS
    with _lock:
        _cache.clear()
        RENDER_CALLS = 0
