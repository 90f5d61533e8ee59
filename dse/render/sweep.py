"""The renderer's entry point for sweeps: image metrics of one design point.

``dse.sweep`` calls :func:`image_metrics` for points with ``outputs: [image]`` or
``[image_error]`` and caches the result per image-affecting config (the keys in
:data:`TIMING_ONLY_KEYS` are left out of its cache key).  Here the volume and the
reference image are cached per scene (and screen), since every point of a sweep
over one scene shares them.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from pathlib import Path

__all__ = ["image_metrics", "TIMING_ONLY_KEYS"]

#: Config keys that never change the machine's image (dotted; a section covers all its
#: keys).  ``rdp.culling`` is not among them: a dispatched ray that misses the box can
#: read a border voxel or a visible value 0 (see docs/renderer.md).  ``vmu.nodes``
#: is not among them either: in tree order a folded VMU composites pass by pass.
TIMING_ONLY_KEYS = ("memory", "vmu.split_banks", "rdp.pixel_test_ns", "rdp.cull_mode",
                    "rdp.span_setup_ns", "rdp.order", "rdp.tile_px",
                    "rdp.ray_setup_ns", "lut.latency_ns", "lut.pipeline_stages",
                    "vcp.node_latency_ns", "vcp.node_pipeline_stages", "sp.pixel_ns",
                    "sp.frame_filter_ns", "sp.double_buffer", "fifo", "host", "run", "name",
                    "description", "pvm", "rdp.count", "rdp.dispatch")

_lock = threading.Lock()
_volumes: "OrderedDict[tuple, object]" = OrderedDict()
_references: "OrderedDict[tuple, object]" = OrderedDict()
_KEEP = 4


def _cached(store, key, make):
    """``store[key]``, made by ``make()`` when missing; the last _KEEP are kept (thread-safe;
    two threads may both make a missing value, the same one)."""
    with _lock:
        if key in store:
            store.move_to_end(key)
            return store[key]
    value = make()
    with _lock:
        store[key] = value
        while len(store) > _KEEP:
            store.popitem(last=False)
    return value


def image_metrics(cfg, scene, *, base_dir: Path | None = None, outputs=("image",)) -> dict:
    """Metrics of the machine's image of ``scene`` (and of its error, for ``image_error``).

    ``image``: ``image_mean`` (mean linear RGB value), ``image_max``, ``rays_dispatched``,
    ``samples``, ``render_wall_s``, ``samples_per_s``.  ``image_error`` adds, against the
    reference renderer: ``psnr_db`` (None when the images are identical), ``rms``,
    ``max_error``, ``mean_error``, ``nan_count``, ``flip_mean``.
    """
    import math

    from ..errors import InputError
    from ..io.images import compare_images
    from ..io.volume import read_scene_volume
    from .emulator import MachineEmulator, check_fits
    from .reference import render_reference

    if scene is None:
        raise InputError("the standard view has no voxels to render; give a scene with "
                         "volume.path or volume.synthetic", source="sweep", key="scenes")
    source = scene.name
    skey = (scene.model_dump_json(), str(base_dir))
    volume = _cached(_volumes, skey, lambda: read_scene_volume(scene, source, base_dir))
    check_fits(volume.dims, cfg, source)
    img = MachineEmulator(cfg, scene, volume, source).render()
    out = {"image_mean": float(img.rgb.mean()), "image_max": float(img.rgb.max()),
           "rays_dispatched": img.rays_dispatched, "samples": img.samples,
           "render_wall_s": img.wall_s, "samples_per_s": img.samples_per_s}
    if "image_error" in outputs:
        w, h = cfg.screen.width, cfg.screen.height
        ref = _cached(_references, skey + (w, h),
                      lambda: render_reference(scene, volume, w, h))
        err = compare_images(img.rgb, ref.rgb)
        out.update({"psnr_db": err.psnr_db if math.isfinite(err.psnr_db) else None,
                    "rms": err.rms, "max_error": err.max_error, "mean_error": err.mean_error,
                    "nan_count": err.nan_count, "flip_mean": err.flip_mean})
    return out
