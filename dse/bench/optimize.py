"""Benchmark: is the search worth having?  Search against exhaustive enumeration and random.

    python -m dse.bench.optimize                  # both spaces, 5 seeds, budget 10 %
    python -m dse.bench.optimize --seeds 3 --space paper-64 --json
    python -m dse.bench.optimize --file my-search.yaml     # any space of choices

For each design space (the built-in ones are small enough to enumerate and
>= 2,000 points; ``--file`` takes any search file whose parameters are all
lists of choices, each of its workloads compared on its own), timed by
``fidelity: auto``, which picks the cheapest exact tier (analytic, or vector
where several pipelines share the rays) — checked on sample points: its error
bound is zero):

1. every point is evaluated by a grid sweep into one store, and each
   workload's exhaustive front and its normalised hypervolume computed (ideal
   and nadir: the best and worst value of each objective on that front);
2. the search (``algorithm: auto``, Optuna's multi-objective TPE) runs with a
   budget of 10 % of the points, for each seed, on the same store (so it
   reads the stored results instead of re-timing them: the budget counts the
   distinct points it asks for, stored or not);
3. so does random search (``algorithm: random``), with the same budget and seeds.

It prints, per space, workload and algorithm, the hypervolume each run reaches as a
fraction of the exhaustive front's, its median over the seeds, and the
targets: the search's median >= 99 %, and above random search's.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["SPACES", "run_space", "main"]

_MODELS = Path(__file__).resolve().parents[2] / "models"

#: name -> scenes (the workloads), derived, parameters (all lists of choices), objectives,
#: constraints (``model`` and ``fidelity`` default to the paper machine and ``auto``).
SPACES = {
    "paper-64": {
        "scenes": ["standard"],
        "derived": {"volume.n": 64, "rdp.count": "pvm.count"},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 130, 160, 200],
            "vmu.nodes": [8, 16, 32, 64],
            "vcp.node_latency_ns": [40, 80, 120, 160, 240],
            "vcp.node_pipeline_stages": [1, 2, 3, 4],
            "pvm.count": [1, 2, 4]},
        "objectives": {"frame_time_s": "min", "cost.vcp_nodes": "min",
                       "memory.cycle_ns": "max"},
        "constraints": ["frame_time_s <= 1/30"]},
    "close-oblique-256": {
        "scenes": [str(_MODELS / "scenes" / "close-oblique.yaml")],
        "derived": {"volume.n": 256, "rdp.count": "pvm.count"},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 130, 160, 200],
            "vmu.nodes": [32, 64, 128, 256],
            "lut.latency_ns": [20, 35, 50, 80],
            "sp.pixel_ns": [25, 50, 100],
            "pvm.count": [1, 2, 4],
            "rdp.culling": [True, False]},
        "objectives": {"frame_time_s": "min", "cost.luts": "min", "sp.pixel_ns": "max"},
        "constraints": ["frame_time_s <= 0.05"]},
}


def _yaml(data: dict) -> str:
    """``data`` as file text (JSON, which is YAML)."""
    return json.dumps(data, indent=1)        # JSON is YAML


def _files(name: str, space: dict, folder: Path, budget: int, seed: int, algorithm: str):
    """Write the space's grid sweep and the search of ``algorithm`` and ``seed`` with
    ``budget`` evaluations into ``folder``; (grid path, search path)."""
    model = space.get("model") or str(_MODELS / "akashi92.yaml")
    fidelity = space.get("fidelity", "auto")
    grid = {"schema_version": 1, "name": f"{name}-grid", "model": model,
            "scenes": list(space["scenes"]), "axes": space["parameters"],
            "derived": space["derived"], "fidelity": fidelity}
    search = {"schema_version": 1, "name": f"{name}-{algorithm}-{seed}", "model": model,
              "scenes": list(space["scenes"]),
              "parameters": {k: {"choices": v} for k, v in space["parameters"].items()},
              "derived": space["derived"], "constraints": space["constraints"],
              "objectives": space["objectives"], "budget": budget, "algorithm": algorithm,
              "seed": seed, "fidelity": fidelity}
    g = folder / f"{name}-grid.yaml"
    g.write_text(_yaml(grid))
    s = folder / f"{name}-{algorithm}-{seed}.yaml"
    s.write_text(_yaml(search))
    return g, s


def space_from_file(path: Path) -> tuple[str, dict]:
    """A design space from a search file whose parameters are all lists of choices."""
    from ..errors import InputError
    from ..optimize import load_search
    spec = load_search(path)          # every problem of the file, as dse optimize says it
    cfg = spec.config
    for key, p in cfg.parameters.items():
        if p.choices is None:
            raise InputError("must be {choices: [...]} to be enumerated by the benchmark",
                             source=str(path), key=f"parameters.{key}")
    base = Path(path).resolve().parent
    scenes = [s if s == "standard" else str((base / s).resolve()) for s in cfg.scenes]
    model = str((base / cfg.model).resolve()) if cfg.model else None
    return Path(path).stem, {"scenes": scenes, "model": model, "derived": dict(cfg.derived),
                             "parameters": {k: list(p.choices)
                                            for k, p in cfg.parameters.items()},
                             "objectives": dict(cfg.objectives),
                             "constraints": list(cfg.constraints),
                             "fidelity": cfg.fidelity}


def _exhaustive(spec, db: Path, scene_index: int):
    """Objective vectors (minimised) of every feasible point of one workload, by hash."""
    import sqlite3
    from ..optimize.fields import objective_value, violation
    conn = sqlite3.connect(db)
    cols = [r[1] for r in conn.execute("PRAGMA table_info(points)")]
    rows = [dict(zip(cols, r)) for r in conn.execute("SELECT * FROM points")]
    conn.close()
    out = {}
    for r in rows:
        if r["status"] != "done" or r["scene_index"] != scene_index:
            continue
        if any(violation(e, r, spec.leaves) > 0 for _, e in spec.result_constraints):
            continue
        out[r["config_hash"]] = [objective_value(r, o.name, o.sense, spec.leaves)
                                 for o in spec.objectives]
    return out


def _check_exact(spec, w, samples: int = 4) -> list[str]:
    """``auto`` picks analytic with a zero error bound on sample points of the space."""
    from ..tiers.dispatch import run_tier
    from ..config.machine import MachineConfig
    from ..machine.timing import machine_timing
    from ..sweep import cache
    from ..sweep.spec import resolve_point
    import numpy as np
    rng = np.random.default_rng(0)
    out = []
    keys = list(spec.config.parameters)
    for k in range(samples):
        values = {key: p.choices[int(rng.integers(len(p.choices)))]
                  for key, p in spec.config.parameters.items()}
        p = resolve_point(spec.sweep, k, dict(values), w)
        if p is None:
            continue
        cfg = MachineConfig.model_validate_json(p.config_json)
        r = run_tier("auto", machine_timing(cfg), cache.stream(w, cfg))
        if r.fidelity == "sampled" or (r.error_bound_ps or 0) != 0:
            raise SystemExit(f"auto chose {r.fidelity} (error bound {r.error_bound_ps} ps) at "
                             f"{values}: no exact tier on this space")
        out.append(", ".join(f"{key}={values[key]}" for key in keys) + f": {r.fidelity}")
    return out


#: Objective scales the hypervolume is measured on: the values as they are, and their
#: logarithms (frame times and costs span decades; on the linear scale the extreme
#: points dominate and random search already scores ~99.9 %).
SCALES = ("linear", "log")
#: The scale the targets are judged on (the harder one).
TARGET_SCALE = "log"


def _scaled(v: list, scale: str) -> list:
    """A minimised objective vector on ``scale``: log10 x of a minimised value (x > 0),
    -log10(-x) of a maximised one (stored negated, x < 0); both keep the order."""
    if scale == "linear":
        return list(v)
    return [math.log10(x) if x > 0 else -math.log10(-x) for x in v]


def _exhaustive_front(feasible: dict, d: int):
    """Per scale, (ideal, nadir, hypervolume) of the exhaustive front of the
    ``feasible`` designs' minimised objective vectors (``d`` objectives), and the
    front itself as a set of vectors."""
    from ..optimize.hypervolume import non_dominated, normalised_hypervolume
    scales = {}
    for scale in SCALES:
        vecs = [_scaled(v, scale) for v in feasible.values()]
        front = [vecs[i] for i in non_dominated(vecs)]
        # Ideal and nadir of the exhaustive front (the usual normalisation: a point
        # worse than the front's worst in some objective adds nothing).
        ideal = [min(v[k] for v in front) for k in range(d)]
        nadir = [max(v[k] for v in front) for k in range(d)]
        scales[scale] = (ideal, nadir, normalised_hypervolume(front, ideal, nadir))
    raw = [list(v) for v in feasible.values()]
    front_set = {tuple(raw[i]) for i in non_dominated(raw)}
    return scales, front_set


def _score_run(res: dict, w, seed: int, wall: float) -> dict:
    """One search run on workload result ``w`` against the exhaustive figures in ``res``:
    its evaluations, the share of the exhaustive front it found, and its hypervolume as a
    ratio of the exhaustive one, per objective scale."""
    from ..optimize.hypervolume import non_dominated, normalised_hypervolume
    feasible, front_set = res["_feasible"], res["_front"]
    found = {tuple(feasible[e.config_hash]) for e in w.evaluations if e.config_hash in feasible}
    run = {"seed": seed, "evaluations": len(w.evaluations), "proposals": w.proposals,
           "wall_s": wall, "front_found": len(found & front_set) / len(front_set)}
    for scale, (ideal, nadir, hv_full) in res["_scales"].items():
        got = [_scaled(feasible[e.config_hash], scale) for e in w.evaluations
               if e.config_hash in feasible]
        hv = normalised_hypervolume([got[i] for i in non_dominated(got)], ideal,
                                    nadir) if got else 0.0
        run[f"ratio_{scale}"] = hv / hv_full if hv_full > 0 else 1.0
    return run


def _summarise(runs: list[dict]) -> dict:
    """The seeds' runs of one algorithm: each, the median share of the front found, and
    the median, least and largest hypervolume ratio per scale."""
    summary = {"per_seed": runs,
               "front_found_median": statistics.median(r["front_found"] for r in runs)}
    for scale in SCALES:
        ratios = [r[f"ratio_{scale}"] for r in runs]
        summary[scale] = {"median_ratio": statistics.median(ratios),
                          "min_ratio": min(ratios), "max_ratio": max(ratios)}
    return summary


def run_space(name: str, space: dict, seeds: int, fraction: float, folder: Path,
              say) -> list[dict]:
    """One result per workload of the space (see the module docstring)."""
    from ..optimize import load_search, run_search
    from ..sweep.run import run_sweep
    size = math.prod(len(v) for v in space["parameters"].values())
    budget = max(1, int(size * fraction))
    store = folder / name
    g, _ = _files(name, space, folder, budget, 0, "auto")
    t0 = time.perf_counter()
    sweep = run_sweep(g, store, jobs=1, progress=False)
    t_grid = time.perf_counter() - t0
    spec0 = load_search(folder / f"{name}-auto-0.yaml")
    d = len(spec0.objectives)
    results = []
    for w in spec0.workloads:
        feasible = _exhaustive(spec0, sweep.db_path, w.index)
        if not feasible:
            say(f"{name} / {w.name}: no feasible design: nothing to compare")
            continue
        scales, front_set = _exhaustive_front(feasible, d)
        say(f"{name} / {w.name}: {size:,} designs ({len(feasible):,} feasible, front of "
            f"{len(front_set)}) enumerated in {t_grid:.1f} s (all workloads); budget {budget}")
        results.append({"space": name, "workload": w.name, "points": size,
                        "feasible": len(feasible), "exhaustive_front": len(front_set),
                        "exhaustive_hypervolume": {k: v[2] for k, v in scales.items()},
                        "budget": budget, "budget_fraction": budget / size, "grid_s": t_grid,
                        "exact_checks": _check_exact(spec0, w), "runs": {},
                        "_feasible": feasible, "_scales": scales, "_front": front_set})
    for algorithm in ("auto", "random"):
        per = {r["workload"]: [] for r in results}
        for seed in range(seeds):
            _, f = _files(name, space, folder, budget, seed, algorithm)
            t0 = time.perf_counter()
            summ = run_search(f, store, jobs=1, progress=False)
            wall = time.perf_counter() - t0
            for res in results:
                w = next(x for x in summ.workloads if x.scene == res["workload"])
                run = _score_run(res, w, seed, wall)
                per[res["workload"]].append(run)
                say(f"  {res['workload']} {algorithm:6s} seed {seed}: {len(w.evaluations)} "
                    "evaluations, "
                    + ", ".join(f"{run[f'ratio_{k}']:.4%} ({k})" for k in SCALES)
                    + f" of the exhaustive hypervolume, {run['front_found']:.0%} of its front "
                    f"({wall:.1f} s for the search)")
        for res in results:
            res["runs"][algorithm] = _summarise(per[res["workload"]])
    for res in results:
        for k in ("_feasible", "_scales", "_front"):
            res.pop(k)
        a = res["runs"]["auto"][TARGET_SCALE]["median_ratio"]
        r = res["runs"]["random"][TARGET_SCALE]["median_ratio"]
        res["meets_99"] = a >= 0.99
        res["beats_random"] = a > r
    return results


def main(argv=None) -> int:
    """The benchmark's command line (``--help``); exit status 0 when every space
    meets 99 % of the exhaustive hypervolume and beats random search, 1 when one
    does not, 2 for a bad search file."""
    ap = argparse.ArgumentParser(prog="python -m dse.bench.optimize", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--space", action="append", choices=sorted(SPACES), default=None,
                    help="a built-in design space (repeatable; default: all)")
    ap.add_argument("--file", action="append", default=[], metavar="SEARCH.yaml",
                    help="a search file whose parameters are all {choices: [...]}: its space "
                         "is enumerated beside the search, each workload on its own "
                         "(repeatable)")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--fraction", type=float, default=0.10,
                    help="budget as a fraction of the space (default 0.10)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    say = (lambda m: print(m, file=sys.stderr, flush=True))
    from ..errors import InputError
    try:
        out = _run(args, say)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    _print(out, args)
    return 0 if all(r["meets_99"] and r["beats_random"] for r in out) else 1


def _run(args, say) -> list[dict]:
    """Every space asked for (named, or from ``--file``), each in a temporary folder."""
    out = []
    with tempfile.TemporaryDirectory(prefix="dse-bench-opt-") as tmp:
        spaces = [(n, SPACES[n]) for n in (args.space or ([] if args.file else list(SPACES)))]
        spaces += [space_from_file(Path(f)) for f in args.file]
        for name, space in spaces:
            out.extend(run_space(name, space, args.seeds, args.fraction, Path(tmp), say))
    return out


def _print(out: list[dict], args) -> None:
    """The results as JSON (``--json``) or a table with the targets' verdicts."""
    if args.json:
        print(json.dumps({"spaces": out}, sort_keys=True))
    else:
        print(f"{'space/workload (scale)':26s} {'points':>7s} {'budget':>7s} {'search (median, min-max)':>30s} "
              f"{'random (median, min-max)':>30s}  targets")
        for r in out:
            for scale in SCALES:
                a, b = r["runs"]["auto"][scale], r["runs"]["random"][scale]
                judged = scale == TARGET_SCALE
                print(f"{r['space'] + '/' + r['workload'] + ' (' + scale + ')':26s} "
                      f"{r['points']:7,d} "
                      f"{r['budget']:7d} "
                      f"{a['median_ratio']:8.2%} ({a['min_ratio']:.2%}-{a['max_ratio']:.2%}) "
                      f"{b['median_ratio']:8.2%} ({b['min_ratio']:.2%}-{b['max_ratio']:.2%})  "
                      + ((f"{'>=99% ok' if r['meets_99'] else '>=99% MISSED'}, "
                          f"{'beats random' if r['beats_random'] else 'does NOT beat random'}")
                         if judged else "(not judged)"))
            print(f"{'':26s} front points found (median): search "
                  f"{r['runs']['auto']['front_found_median']:.0%}, random "
                  f"{r['runs']['random']['front_found_median']:.0%} of "
                  f"{r['exhaustive_front']}")


if __name__ == "__main__":
    sys.exit(main())
