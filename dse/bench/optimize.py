"""Benchmark: does the search beat random search?  On spaces evaluated once, exhaustively.

    python -m dse.bench.optimize                       # every space, 5 % and 10 %, 5 seeds
    python -m dse.bench.optimize --quick               # one space of 3 objectives, one of 4
    python -m dse.bench.optimize --space paper-512 --algorithm nsga2 --algorithm pymoo-nsga2
    python -m dse.bench.optimize --file my-search.yaml # any space of choices

For each design space (:mod:`dse.bench.optimize_spaces`: the paper's machine, 2 to 4
objectives, about 1,000 to 2,600 designs; ``--file`` takes a search file whose
parameters are all lists of choices, each workload compared on its own):

1. every design is timed once at the search's fidelity (``auto``: the cheapest exact
   tier) into a lookup table (:mod:`dse.bench.optimize_table`, cached), and the
   exhaustive front's hypervolume computed on the log scale between the front's ideal
   and nadir (docs/optimize.md);
2. random search is run 101 times per budget (a uniform sample without replacement of
   the designs that are points: Optuna's random sampler with repeats free), giving its
   median and 90th percentile;
3. each algorithm (``auto``, the search's default, unless ``--algorithm`` names others:
   ``tpe`` takes minutes per space here, its categorical proposals repeating) runs with budgets of 5 % and 10 % of the space and seeds 0..4,
   proposing in rounds of 8 as ``dse optimize`` does and looking its evaluations up in
   the table (:mod:`dse.bench.optimize_runs`; the budget counts the distinct designs it
   evaluates).

It prints, per space, budget and algorithm, the median and spread (least - largest)
of the hypervolume as a share of the exhaustive one, and the share of the front's
designs found, beside random search's median and 90th percentile.  The target: the
median of the seeds above random search's 90th percentile (where that percentile is
already the whole hypervolume, nothing is above it: reaching it counts).  Exit status
0 when ``auto`` meets the target everywhere, 1 when not, 2 for a bad search file.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from .optimize_spaces import QUICK, SPACES

__all__ = ["run_space", "main", "RANDOM_REPEATS", "FRACTIONS"]

#: Random search runs per budget (its median and 90th percentile).
RANDOM_REPEATS = 101
#: Budgets as shares of the space.
FRACTIONS = (0.05, 0.10)
#: Algorithms compared by default.
DEFAULT_ALGORITHMS = ("auto",)
_FULL = 1 - 1e-9


def space_from_file(path: Path) -> tuple[str, dict]:
    """The search data of a file whose parameters are all lists of choices, its paths
    made absolute; (name, data)."""
    from ..config.load import read_yaml_file
    from ..errors import InputError
    from ..optimize import load_search
    spec = load_search(path)          # every problem of the file, as dse optimize says it
    if spec.config.levels() is None:
        key = next(k for k, p in spec.config.parameters.items() if p.choices is None)
        raise InputError("must be {choices: [...]} (or a short whole-number range) to be "
                         "enumerated by the benchmark", source=str(path),
                         key=f"parameters.{key}")
    data = dict(read_yaml_file(Path(path)))
    base = Path(path).resolve().parent
    data["scenes"] = [s if s == "standard" else str((base / s).resolve())
                      for s in spec.config.scenes]
    if spec.config.model:
        data["model"] = str((base / spec.config.model).resolve())
    return Path(path).stem, data


def _target(median: float, p90: float) -> bool:
    """The median above random search's 90th percentile (reaching a full one counts)."""
    return median > p90 or (p90 >= _FULL and median >= _FULL)


def _compare(table, ex, algorithms, seeds: int, fraction: float) -> dict:
    """One budget of one table: random search's figures and each algorithm's runs."""
    from .optimize_runs import run_algorithm, score
    budget = max(1, int(table.size * fraction))
    rnd = [score(table, ex, run_algorithm(table, "random-numpy", budget, s))[0]
           for s in range(RANDOM_REPEATS)]
    out = {"budget": budget, "fraction": fraction,
           "random": {"median": statistics.median(rnd), "p90": float(np.percentile(rnd, 90)),
                      "repeats": RANDOM_REPEATS}, "runs": {}}
    for algo in algorithms:
        t0 = time.perf_counter()
        per = []
        for seed in range(seeds):
            done = run_algorithm(table, algo, budget, seed)
            hv, found = score(table, ex, done)
            per.append({"seed": seed, "hypervolume": hv, "front_found": found,
                        "evaluations": len(done)})
        hvs = [r["hypervolume"] for r in per]
        med = statistics.median(hvs)
        out["runs"][algo] = {"per_seed": per, "median": med, "min": min(hvs), "max": max(hvs),
                             "front_found_median": statistics.median(r["front_found"]
                                                                     for r in per),
                             "meets_target": _target(med, out["random"]["p90"]),
                             "wall_s": time.perf_counter() - t0}
    return out


def run_space(name: str, data: dict, algorithms, seeds: int, fractions, cache, say) -> list:
    """One result per workload of the search ``data``: its table's figures and, per
    budget, the comparison (see the module docstring)."""
    from ..optimize import search_from_data
    from .optimize_runs import exhaustive
    from .optimize_table import load_or_build
    results = []
    n_workloads = len(search_from_data(data, name).workloads)
    for wi in range(n_workloads):
        t0 = time.perf_counter()
        table = load_or_build(data, name, cache, say=None, workload=wi)
        t_table = time.perf_counter() - t0
        ex = exhaustive(table)
        if not ex["feasible"]:
            say(f"{name}: no feasible design: nothing to compare")
            continue
        say(f"{name}: {table.size:,} designs ({ex['feasible']:,} feasible, front of "
            f"{len(ex['front'])}, {len(table.objectives)} objectives), table in "
            f"{t_table:.1f} s")
        res = {"space": name, "workload": wi, "points": table.size,
               "feasible": ex["feasible"], "exhaustive_front": len(ex["front"]),
               "objectives": [o for o, _ in table.objectives], "table_s": t_table,
               "budgets": []}
        for f in fractions:
            res["budgets"].append(_compare(table, ex, algorithms, seeds, f))
            say(_lines(res, res["budgets"][-1]))
        results.append(res)
    return results


def _lines(res: dict, b: dict) -> str:
    """The table rows of one budget of one space."""
    rows = []
    for algo, r in b["runs"].items():
        rows.append(f"{res['space'][:20]:20s} {len(res['objectives'])} {b['budget']:5d} "
                    f"{b['fraction']:4.0%} {algo:14s} {r['median']:.4f} "
                    f"({r['min']:.4f}-{r['max']:.4f}) {r['front_found_median']:5.0%}   "
                    f"{b['random']['median']:.4f} {b['random']['p90']:.4f}  "
                    f"{'met' if r['meets_target'] else 'MISSED'}")
    return "\n".join(rows)


HEADER = (f"{'space':20s} d {'budget':>5s} {'':4s} {'algorithm':14s} {'hypervolume: median (spread)':28s}"
          f" front  random: median p90  target")


def main(argv=None) -> int:
    """The benchmark's command line (``--help``); exit status 0 when ``auto`` meets the
    target on every space and budget, 1 when not, 2 for a bad search file."""
    from .optimize_runs import ALGORITHMS
    from .optimize_table import CACHE_DIR
    ap = argparse.ArgumentParser(prog="python -m dse.bench.optimize", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--space", action="append", choices=sorted(SPACES), default=None,
                    help="a built-in design space (repeatable; default: all)")
    ap.add_argument("--quick", action="store_true",
                    help=f"only {' and '.join(QUICK)} (3 and 4 objectives)")
    ap.add_argument("--file", action="append", default=[], metavar="SEARCH.yaml",
                    help="a search file whose parameters are all {choices: [...]} "
                         "(repeatable)")
    ap.add_argument("--algorithm", action="append", choices=ALGORITHMS, default=None,
                    help="an algorithm to compare (repeatable; default: auto; "
                         "pymoo-* need pymoo installed)")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--fraction", type=float, action="append", default=None,
                    help="a budget as a share of the space (repeatable; default 0.05 and "
                         "0.10)")
    ap.add_argument("--cache", default=str(CACHE_DIR),
                    help=f"folder of the lookup tables (default {CACHE_DIR})")
    ap.add_argument("--no-cache", action="store_true", help="time every space anew")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    say = (lambda m: print(m, file=sys.stderr, flush=True))
    from ..errors import InputError
    try:
        out = _run(args, say)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps({"spaces": out}, sort_keys=True))
    else:
        print(HEADER)
        for res in out:
            for b in res["budgets"]:
                print(_lines(res, b))
    met = all(b["runs"]["auto"]["meets_target"] for r in out for b in r["budgets"]
              if "auto" in b["runs"])
    return 0 if met else 1


def _run(args, say) -> list:
    """Every space asked for (named, ``--quick``, or from ``--file``)."""
    from .optimize_table import search_data
    names = args.space or (list(QUICK) if args.quick else
                           ([] if args.file else list(SPACES)))
    spaces = [(n, search_data(n, SPACES[n])) for n in names]
    spaces += [space_from_file(Path(f)) for f in args.file]
    algorithms = tuple(dict.fromkeys(args.algorithm or DEFAULT_ALGORITHMS))
    fractions = tuple(args.fraction or FRACTIONS)
    cache = None if args.no_cache else Path(args.cache)
    t0 = time.perf_counter()
    out = []
    for name, data in spaces:
        out.extend(run_space(name, data, algorithms, args.seeds, fractions, cache, say))
    say(f"benchmark: {time.perf_counter() - t0:.0f} s")
    return out


if __name__ == "__main__":
    sys.exit(main())
