"""Evaluating sweep points (this is what runs in the workers).

A worker gets a :class:`ChunkContext` (the tier, outputs and scenes, the same
for a whole sweep) and a list of tasks ``(point_index, config_hash,
scene_index, seed, config_json)``; it returns one :class:`Outcome` per task.
A point that raises becomes a ``failed`` outcome carrying the message: one
bad point never stops the chunk.  A point whose parts cannot meet its config (a
memory part slower than ``memory.cycle_ns`` or of another kind) is infeasible: a
``failed`` outcome whose message begins ``infeasible:`` and names the key and the part.

How a point reaches its tier:

- ``analytic`` on a machine whose ray counts describe the frame
  (:func:`dse.machine.dispatch.needs_stream` false):
  :func:`dse.tiers.analytic.simulate_analytic` from the cached dispatch counts (no ray
  stream, no voxels);
- every other case: :func:`dse.tiers.run_tier` on the cached ray stream, with the
  point's own seed (the sampled tier draws from it).
"""

from __future__ import annotations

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


class Infeasible(Exception):
    """A point whose parts cannot meet its config (stored as failed, ``infeasible: ...``)."""


def _parts(cfg):
    """The point's parts, read and checked (:class:`Infeasible` when they do not fit)."""
    from ..cost import PartMismatch, machine_parts
    try:
        return machine_parts(cfg)
    except PartMismatch as exc:
        raise Infeasible(str(exc)) from None


def _timing_result(fidelity: str, cfg, scene_entry, seed: int):
    """The point's timing result, with what it costs on its parts: the analytic tier from
    the cached counts when they describe the frame, else :func:`dse.tiers.run_tier` on the
    cached ray stream."""
    from ..api import with_design_cost
    from ..machine.dispatch import needs_stream
    from ..machine.timing import machine_timing
    parts = _parts(cfg)
    dims = scene_entry.volume_dims(cfg.volume.n)
    reads = None
    if fidelity == "analytic" and not needs_stream(cfg):
        from ..tiers.analytic import simulate_analytic
        pixels, dispatched = cache.counts(scene_entry, cfg)
        result = simulate_analytic(machine_timing(cfg), pixels=pixels, dispatched=dispatched)
    else:
        from ..tiers.dispatch import run_tier
        stream = cache.stream(scene_entry, cfg)
        result = run_tier(fidelity, machine_timing(cfg), stream, seed=seed)
        reads = stream.memory_reads()
    return with_design_cost(cfg, result, dims, parts, reads=reads)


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
    except Infeasible as exc:
        return Outcome(index, config_hash, "failed", {}, f"infeasible: {exc}",
                       time.perf_counter() - t0)
    except Exception as exc:   # broad on purpose: a failing point is stored, the sweep goes on
        last = traceback.extract_tb(exc.__traceback__)[-1:] if exc.__traceback__ else []
        where = f" (at {Path(last[0].filename).name}:{last[0].lineno})" if last else ""
        message = f"{type(exc).__name__}: {exc}{where}"
        return Outcome(index, config_hash, "failed", {}, message, time.perf_counter() - t0)


def evaluate_chunk(ctx: ChunkContext, tasks: list) -> list[Outcome]:
    """Evaluate tasks in order (the unit of work sent to an executor)."""
    return [evaluate_point(ctx, t) for t in tasks]
