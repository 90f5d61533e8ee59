"""Benchmark of the fidelity tiers: run time against error, on a committed set of design points.

Every point of the sweep file (``sweeps/bench/tiers.yaml``, or ``quick.yaml``)
runs through every tier.  The event tier is the reference: each other tier's
error is |frame time - event frame time| / event frame time.  Per point and
tier the figure is the wall time of the tier given the ray stream (building
the stream is the same for every tier and is reported on its own):

* analytic: design points per second (machine timing + closed form, repeated
  for ``analytic_min_s``; the ray counts are the sweep cache's job);
* vector: best of ``vector_repeats`` runs after one warm-up (compiled code
  loaded);
* event: one run;
* sampled: one run per seed, its 99 % interval checked against the event
  answer (coverage) and its half-width;
* auto: one run; which tier it chose.

Beside them: the event kernel's events per second against SimPy's, both on
the kernel benchmark's tandem model (``dse.bench.kernel``) and on the machine
model itself, and the renderer's samples per second against VTK's when the
renderer's benchmark exists.  Wall times depend on the machine and its load;
they are reported, never asserted.
"""

from __future__ import annotations

import platform
import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np

from ..config.base import dump
from ..config.machine import MachineConfig
from ..config.scene import SceneConfig

__all__ = ["BenchPoint", "load_points", "bench_point", "run_bench", "TARGETS"]

#: The benchmark's targets (summary.md says which are met; measured on 2 cores).
TARGETS = {
    "analytic_points_per_s": 10_000,
    "vector_frame_s": 0.020,
    "vector_rel_error": 1e-9,
    "event_frame_s": 3.0,
    "kernel_ratio": 3.0,
    "sampled_speedup": 20.0,
    "sampled_coverage": 0.99,
    "sampled_half_width": 0.01,
    "quick_s": 60.0,
}


@dataclass(frozen=True)
class BenchPoint:
    """One design point of the benchmark's sweep file.

    index, label: its place in the sweep and the keys it changes from the base model
    cfg: the validated machine;  scene: its scene (None: the standard view)
    scene_source, base_dir: the scene's name in messages and the folder its volume file
    is read from
    """
    index: int
    label: str
    cfg: MachineConfig
    scene: Optional[SceneConfig]
    scene_source: str
    base_dir: Optional[Path]


def _label(values: dict, base: dict) -> str:
    """The keys a point changes from the base model, as key=value."""
    parts = [f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
             for k, v in values.items() if base.get(k) != v]
    return ", ".join(parts) or "base model"


def load_points(path: str | Path) -> list[BenchPoint]:
    """The design points of the sweep file at ``path``, expanded by :mod:`dse.sweep` (its
    axes, design and constraints), as :class:`BenchPoint` s in the sweep's order.  Raises
    InputError for a bad sweep file."""
    from ..sweep.spec import load_sweep, plan_points
    spec = load_sweep(path)
    base = dict(spec.default_flat, **spec.base_flat)
    out = []
    for p in plan_points(spec):
        entry = spec.scenes[p.scene_index]
        cfg = MachineConfig.model_validate_json(p.config_json)
        out.append(BenchPoint(index=p.index, label=_label(p.values, base), cfg=cfg,
                              scene=entry.config, scene_source=entry.source,
                              base_dir=Path(entry.base_dir) if entry.base_dir else None))
    return out


def _rel(a: float, ref: float) -> float:
    """|a - ref| / ref (0 or 1 when ``ref`` is 0: equal or not)."""
    return abs(a - ref) / ref if ref else float(a != ref)


def bench_point(point: BenchPoint, *, sampled_seeds: int = 3, analytic_min_s: float = 0.1,
                vector_repeats: int = 3) -> dict:
    """Every tier on ``point``: per tier its wall time given the ray stream and its error
    against the event tier's frame time.  ``sampled_seeds``: runs of the sampled tier
    (its interval's coverage and half-width over them); ``analytic_min_s``: how long the
    analytic tier is repeated to time it; ``vector_repeats``: timed runs of the vector
    tier after a warm-up.  Returns a JSON-safe dict (a row of summary.json's points)."""
    from ..geometry.view import resolve_geometry
    from ..machine.dispatch import ray_stream
    from ..tiers.dispatch import run_tier
    from ..tiers.event import simulate_event
    from ..machine.raycost import for_stream
    from ..machine.timing import machine_timing
    from ..tiers.analytic import analytic_exact, simulate_analytic
    from ..tiers.sampled import simulate_sampled
    from ..tiers.vector import simulate_vector

    cfg = point.cfg
    t0 = time.perf_counter()
    geom = resolve_geometry(cfg, point.scene, point.scene_source, point.base_dir)
    stream = ray_stream(cfg, geom)
    stream_s = time.perf_counter() - t0
    timing = for_stream(machine_timing(cfg), stream)
    row: dict[str, Any] = {"index": point.index, "label": point.label,
                           "screen": [cfg.screen.width, cfg.screen.height],
                           "frames": cfg.run.frames, "rays": stream.dispatched,
                           "pixels": stream.pixels, "stream_s": stream_s}
    # event: the reference
    t0 = time.perf_counter()
    ev = simulate_event(timing, stream)
    event_s = time.perf_counter() - t0
    ref = ev.frame_time_ps
    row["event"] = {"wall_s": event_s, "frame_time_s": ev.frame_time_s, "events": ev.events,
                    "events_per_s": (ev.events / event_s) if ev.events else None}
    # analytic: design points per second from a machine config and the ray counts
    pixels, dispatched = stream.pixels, stream.dispatched
    n, t0 = 0, time.perf_counter()
    while True:
        an = simulate_analytic(machine_timing(cfg), pixels=pixels, dispatched=dispatched)
        n += 1
        el = time.perf_counter() - t0
        if el >= analytic_min_s:
            break
    exact, why = analytic_exact(timing, pixels, dispatched)
    row["analytic"] = {"wall_s": el / n, "points_per_s": n / el, "rel_error": _rel(
        an.frame_time_ps, ref), "claims_exact": exact}
    # vector: warm up once (compiled code loaded), then the best of a few runs
    simulate_vector(timing, stream)
    walls = []
    for _ in range(max(1, vector_repeats)):
        t0 = time.perf_counter()
        vec = simulate_vector(timing, stream)
        walls.append(time.perf_counter() - t0)
    row["vector"] = {"wall_s": min(walls), "rel_error": _rel(vec.frame_time_ps, ref)}
    # sampled: one run per seed
    runs = []
    for seed in range(sampled_seeds):
        t0 = time.perf_counter()
        r = simulate_sampled(timing, stream, np.random.default_rng(seed))
        wall = time.perf_counter() - t0
        lo, hi = r.ci_ps
        runs.append({"seed": seed, "wall_s": wall, "rel_error": _rel(r.frame_time_ps, ref),
                     "covered": bool(lo <= ref <= hi), "half_width": (hi - lo) / 2 / ref,
                     "rays_simulated": r.extra.get("rays_simulated")})
    row["sampled"] = {
        "wall_s": statistics.median(x["wall_s"] for x in runs),
        "rel_error": max(x["rel_error"] for x in runs),
        "coverage": sum(x["covered"] for x in runs) / len(runs),
        "half_width": max(x["half_width"] for x in runs),
        "speedup_vs_event": event_s / statistics.median(x["wall_s"] for x in runs),
        "runs": runs}
    # auto
    t0 = time.perf_counter()
    au = run_tier("auto", timing, stream)
    row["auto"] = {"wall_s": time.perf_counter() - t0, "rel_error": _rel(au.frame_time_ps, ref),
                   "chose": au.fidelity, "why": au.why}
    return row


def _summary(rows: list[dict]) -> dict:
    """Per tier over ``rows`` (:func:`bench_point`'s): wall time and error against the
    event tier, median and worst; the analytic tier's points per second and the sampled
    tier's coverage and half-widths over all its runs."""
    out = {}
    for tier in ("analytic", "vector", "sampled", "auto", "event"):
        walls = [r[tier]["wall_s"] for r in rows]
        s = {"wall_s_median": statistics.median(walls), "wall_s_worst": max(walls)}
        if tier != "event":
            errs = [r[tier]["rel_error"] for r in rows]
            s.update(rel_error_median=statistics.median(errs), rel_error_worst=max(errs))
        out[tier] = s
    out["analytic"]["points_per_s_median"] = statistics.median(
        r["analytic"]["points_per_s"] for r in rows)
    runs = [x for r in rows for x in r["sampled"]["runs"]]
    out["sampled"].update(
        runs=len(runs), coverage=sum(x["covered"] for x in runs) / len(runs),
        half_width_worst=max(x["half_width"] for x in runs),
        half_width_median=statistics.median(x["half_width"] for x in runs))
    return out


def kernel_figures(quick: bool) -> dict:
    """Events per second of dse.sim against SimPy: on ``dse.bench.kernel``'s tandem model
    ("tandem") and on the machine's standard view, 256^2 with ``quick`` else 512^2
    ("machine"); each ``{"skipped": why}`` without SimPy (a test extra)."""
    out: dict[str, Any] = {}
    try:
        from .kernel import compare_kernels
        r = compare_kernels(n_jobs=20_000 if quick else 100_000, repeats=2 if quick else 3)
        out["tandem"] = {"model": r["model"], "simpy_events_per_s": r["simpy"]["events_per_s"],
                         "dse_sim_events_per_s": r["dse.sim"]["events_per_s"],
                         "ratio": r["ratio"], "simpy_version": r["simpy"]["version"]}
    except ImportError as exc:          # simpy is a test extra
        out["tandem"] = {"skipped": str(exc)}
    try:
        import simpy
    except ImportError as exc:
        out["machine"] = {"skipped": str(exc)}
        return out
    from ..geometry.view import resolve_geometry
    from ..machine.dispatch import ray_stream
    from ..tiers.event import simulate_event
    from ..machine.raycost import for_stream
    from ..machine.timing import machine_timing
    side = 256 if quick else 512
    cfg = MachineConfig.model_validate({"screen": {"width": side, "height": side}})
    stream = ray_stream(cfg, resolve_geometry(cfg, None))
    timing = for_stream(machine_timing(cfg), stream)
    t0 = time.perf_counter()
    ours = simulate_event(timing, stream)
    ours_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    theirs = simulate_event(timing, stream, kernel=simpy)
    theirs_s = time.perf_counter() - t0
    # Both kernels process the same events (dse.bench.kernel checks this on its model),
    # so the machine's event count is dse.sim's for both.
    out["machine"] = {"screen": [side, side], "events": ours.events,
                      "dse_sim_s": ours_s, "simpy_s": theirs_s,
                      "dse_sim_events_per_s": ours.events / ours_s,
                      "simpy_events_per_s": ours.events / theirs_s,
                      "ratio": theirs_s / ours_s,
                      "same_frame_time": ours.frame_time_ps == theirs.frame_time_ps}
    return out


def renderer_figures(quick: bool) -> dict:
    """The renderer's samples/s beside VTK's (``dse.bench.render``): per renderer its best
    frame time and samples per second, or ``{"failed": ...}`` when the run fails (VTK
    missing, say), which does not stop the tier report."""
    from .render import run_benchmark
    try:
        res = run_benchmark(size=128, screen=256, repeat=1) if quick else run_benchmark()
    except Exception as exc:    # another component's failure must not sink the tier report
        return {"failed": f"{type(exc).__name__}: {exc}"}
    return {"size": res.get("size"), "screen": res.get("screen"), "repeat": res.get("repeat"),
            "rows": {k: {"frame_s": v["frame_s"], "samples_per_s": v["samples_per_s"]}
                     for k, v in res.get("rows", {}).items()}}


def run_bench(sweep: str | Path, *, quick: bool = False,
              progress: Callable[[str], None] | None = None) -> dict:
    """The whole benchmark on the sweep file ``sweep``: every point's tiers
    (:func:`bench_point`; 3 sampled seeds with ``quick``, else 10), the event kernel
    against SimPy, the renderer against VTK, the summary and each target's check.
    ``progress`` is called with a message per step.  Returns one JSON-safe dict (what
    summary.json holds); InputError when the sweep has no points."""
    say = progress or (lambda msg: None)
    t_start = time.perf_counter()
    points = load_points(sweep)
    if not points:
        from ..errors import InputError
        raise InputError("has no design points (every candidate was dropped)",
                         source=str(sweep), key="constraints")
    seeds = 3 if quick else 10
    rows = []
    for p in points:
        say(f"point {p.index}: {p.label}")
        rows.append(bench_point(p, sampled_seeds=seeds))
    say("event kernel against SimPy")
    kernels = kernel_figures(quick)
    say("renderer against VTK")
    renderer = renderer_figures(quick)
    summary = _summary(rows)
    result = {"sweep": str(sweep), "quick": quick, "points": rows, "tiers": summary,
              "kernel": kernels, "renderer": renderer,
              "python": f"{platform.python_implementation()} {platform.python_version()}",
              "machine": platform.machine(), "targets": TARGETS,
              "base_model": dump(points[0].cfg) if points else None}
    result["checks"] = _checks(result)
    result["total_s"] = time.perf_counter() - t_start
    if quick:
        result["checks"]["quick_s"] = {"value": result["total_s"], "target": TARGETS["quick_s"],
                                       "op": "<=", "met": result["total_s"] <= TARGETS["quick_s"]}
    return result


def _checks(result: dict) -> dict:
    """Each of :data:`TARGETS` against its measured figure in ``result`` (the tier figures
    of the single-frame 512 x 512 points, or the first point without them): {name: {value,
    target, op, met}}, ``met`` None where the figure is missing."""
    rows = result["points"]
    big = [r for r in rows if r["screen"] == [512, 512] and r["frames"] == 1]
    base = big[0] if big else rows[0]
    s = result["tiers"]
    k = result["kernel"]
    checks = {
        "analytic_points_per_s": (s["analytic"]["points_per_s_median"], ">="),
        "vector_frame_s": (max(r["vector"]["wall_s"] for r in big) if big else None, "<="),
        "vector_rel_error": (s["vector"]["rel_error_worst"], "<="),
        "event_frame_s": (base["event"]["wall_s"], "<="),
        "kernel_ratio": (k.get("machine", {}).get("ratio"), ">="),
        "sampled_speedup": (min(r["sampled"]["speedup_vs_event"] for r in big)
                            if big else None, ">="),
        "sampled_coverage": (s["sampled"]["coverage"], ">="),
        "sampled_half_width": (s["sampled"]["half_width_worst"], "<="),
    }
    out = {}
    for name, (value, op) in checks.items():
        target = TARGETS[name]
        met = None if value is None else bool(value >= target if op == ">=" else value <= target)
        out[name] = {"value": value, "target": target, "op": op, "met": met}
    if "tandem" in k and "ratio" in k["tandem"]:
        out["kernel_ratio_tandem"] = {"value": k["tandem"]["ratio"], "target": 3.0, "op": ">=",
                                      "met": k["tandem"]["ratio"] >= 3.0}
    return out
