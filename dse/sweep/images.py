"""Image outputs of a sweep: the renderer's metrics of a point, cached per image.

The sweep does not render.  For ``outputs: [image]`` or ``[image_error]`` it
calls the renderer's sweep entry point::

    dse.render.image_metrics(cfg, scene, *, base_dir, outputs) -> Mapping[str, value]

(``cfg`` a MachineConfig, ``scene`` a SceneConfig or None for the standard
view, ``base_dir`` the scene file's folder, ``outputs`` the wanted outputs;
the values are numbers or strings, their names carry units, e.g.
``psnr_db``).

Images depend only on the image-affecting part of a config, so metrics are
cached per (scene, config without the renderer's ``TIMING_ONLY_KEYS``, outputs):
points that differ only in timing share one rendering.  The cache lives in
each worker process and keeps the ``_CACHE_SIZE`` most recent images.
"""

from __future__ import annotations

import json
import threading
from collections import OrderedDict

__all__ = ["image_metrics", "image_key", "clear"]

_CACHE_SIZE = 256
_cache: "OrderedDict[tuple, dict]" = OrderedDict()
_lock = threading.Lock()


def _renderer():
    """The renderer module (imported on first use: it is not needed for timing)."""
    import dse.render
    return dse.render


def image_key(config: dict, scene_key: str, timing_only: tuple[str, ...]) -> str:
    """The cache key of a point's image: ``scene_key``, then the canonical JSON of
    ``config`` (the resolved machine config as plain data) with every ``timing_only``
    key removed (a dotted key, or a section name for the whole section)."""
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
    """The renderer's metrics for one point (``cfg`` the MachineConfig, ``config`` the same
    as plain data, ``scene_entry`` a :class:`dse.sweep.spec.SceneEntry`); a new dict,
    shared in content by every point with the same image.  What the renderer raises
    propagates (the point is then stored as failed)."""
    from pathlib import Path
    mod = _renderer()
    key = (image_key(config, scene_entry.key, tuple(mod.TIMING_ONLY_KEYS)),
           tuple(sorted(outputs)))
    with _lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return dict(hit)
    base_dir = Path(scene_entry.base_dir) if scene_entry.base_dir else None
    metrics = dict(mod.image_metrics(cfg, scene_entry.config, base_dir=base_dir,
                                     outputs=tuple(outputs)))
    with _lock:
        _cache[key] = metrics
        while len(_cache) > _CACHE_SIZE:
            _cache.popitem(last=False)
    return dict(metrics)


def clear() -> None:
    """Forget cached image metrics (tests; a long-lived worker between sweeps)."""
    with _lock:
        _cache.clear()
