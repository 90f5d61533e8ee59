"""Evaluating sweep points (this is what runs in the workers).

A worker gets a :class:`ChunkContext` (the tier, outputs and scenes, the same
for a whole sweep) and a list of tasks ``(point_index, config_hash,
scene_index, seed, config_json)``; it returns one :class:`Outcome` per task.
A point that raises becomes a ``failed`` outcome carrying the message: one
bad point never stops the chunk.

How a point reaches its tier:

- ``analytic``: :func:`dse.tiers.analytic.simulate_analytic` from the cached
  dispatch counts (no ray stream, no voxels);
- any other tier listed in ``dse.api.FIDELITIES``: ``dse.api.run_tier(name,
  timing, stream, seed=...)`` on the cached ray stream, with the point's own
  seed (stochastic tiers draw from it).  Without ``run_tier`` (an older
  ``dse.api``), ``event`` calls :func:`dse.machine.simulate_event` on the
  cached stream and other tiers go through ``dse.api.simulate``, which
  recomputes the geometry for every point.
"""

from __future__ import annotations

import inspect
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from . import cache
from .metrics import flatten_metrics

__all__ = ["ChunkContext", "Outcome", "evaluate_chunk", "evaluate_point"]


@dataclass(frozen=True)
class ChunkContext:
    """What every point of a sweep shares."""
    fidelity: str
    outputs: tuple[str, ...]
    scenes: tuple            # of dse.sweep.spec.SceneEntry


@dataclass
class Outcome:
    """One evaluated point: status ``done`` or ``failed``, metrics or the error."""
    index: int
    config_hash: str
    status: str
    metrics: dict = field(default_factory=dict)
    error: Optional[str] = None
    wall_s: float = 0.0


def _accepts(fn, name: str) -> bool:
    try:
        return name in inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return False


def _timing_result(fidelity: str, cfg, scene_entry, seed: int):
    from .. import api
    from ..machine.timing import machine_timing
    if fidelity == "analytic" and not getattr(api, "needs_stream", lambda c: False)(cfg):
        from ..tiers.analytic import simulate_analytic
        pixels, dispatched = cache.counts(scene_entry, cfg)
        return simulate_analytic(machine_timing(cfg), pixels=pixels, dispatched=dispatched)
    run_tier = getattr(api, "run_tier", None)
    if run_tier is not None:
        kwargs = {"seed": seed} if _accepts(run_tier, "seed") else {}
        return run_tier(fidelity, machine_timing(cfg), cache.stream(scene_entry, cfg), **kwargs)
    if fidelity == "event":
        from ..machine.assemble import simulate_event
        return simulate_event(machine_timing(cfg), cache.stream(scene_entry, cfg))
    kwargs = {"seed": seed} if _accepts(api.simulate, "seed") else {}
    base = Path(scene_entry.base_dir) if scene_entry.base_dir else None
    return api.simulate(cfg, scene_entry.config, fidelity=fidelity, source=scene_entry.source,
                        base_dir=base, **kwargs)


def evaluate_point(ctx: ChunkContext, task: tuple) -> Outcome:
    """Evaluate one task; never raises for a problem of the point itself."""
    index, config_hash, scene_index, seed, config_json = task
    t0 = time.perf_counter()
    try:
        from ..config.machine import MachineConfig
        cfg = MachineConfig.model_validate_json(config_json)
        scene_entry = ctx.scenes[scene_index]
        result = _timing_result(ctx.fidelity, cfg, scene_entry, seed)
        metrics = flatten_metrics(result.to_json())
        if any(o != "timing" for o in ctx.outputs):
            import json
            from .images import image_metrics
            metrics.update(flatten_metrics(image_metrics(
                cfg, json.loads(config_json), scene_entry, ctx.outputs)))
        return Outcome(index, config_hash, "done", metrics, None, time.perf_counter() - t0)
    except Exception as exc:   # broad on purpose: a failing point is stored, the sweep goes on
        last = traceback.extract_tb(exc.__traceback__)[-1:] if exc.__traceback__ else []
        where = f" (at {Path(last[0].filename).name}:{last[0].lineno})" if last else ""
        message = f"{type(exc).__name__}: {exc}{where}"
        return Outcome(index, config_hash, "failed", {}, message, time.perf_counter() - t0)


def evaluate_chunk(ctx: ChunkContext, tasks: list) -> list[Outcome]:
    """Evaluate tasks in order (the unit of work sent to an executor)."""
    return [evaluate_point(ctx, t) for t in tasks]
