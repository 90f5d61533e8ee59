"""Search algorithms run on a lookup table (:mod:`dse.bench.optimize_table`), and scored.

A run proposes designs in rounds of ``batch`` as ``dse optimize`` does (the sampler
re-seeded every round from the seed and the round number), looks each proposal up
in the table instead of timing it, and stops when ``budget`` distinct designs are
evaluated or after 20 x budget proposals.  A design a parameter constraint drops, or
that is no valid machine, costs nothing; a repeat costs nothing.  ``auto`` is the
proposer ``dse optimize`` uses (:mod:`dse.optimize.pareto_local`); the others are
Optuna's samplers (:data:`OPTUNA_SAMPLERS`) and ``random-numpy``, a uniform sample
without replacement of the designs that are points (the random search baseline of
many repeats: the same distribution as Optuna's random sampler with repeats free).

:func:`score` gives a run's hypervolume on the log scale, normalised between the
exhaustive front's ideal and nadir (as ``docs/optimize.md`` defines it) as a share of
the exhaustive front's, and the share of the front's designs it evaluated.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

__all__ = ["run_algorithm", "score", "exhaustive", "OPTUNA_SAMPLERS", "PYMOO_ALGORITHMS",
           "ALGORITHMS"]

MAX_PROPOSALS_PER_BUDGET = 20


def _tpe(**kw) -> Callable:
    """A factory of Optuna's TPE sampler with ``kw`` (n_startup from the budget)."""
    def make(seed, budget):
        """The sampler for one round."""
        import optuna
        args = dict(kw)
        if args.pop("startup_share", None) is not None:
            args["n_startup_trials"] = max(10, budget // 10)
        return optuna.samplers.TPESampler(seed=seed, **args)
    return make


def _named(cls_name: str, **kw) -> Callable:
    """A factory of the Optuna sampler ``cls_name`` with ``kw``."""
    def make(seed, budget):
        """The sampler for one round."""
        import optuna
        cls = getattr(optuna.samplers, cls_name)
        args = dict(kw)
        if cls_name in ("NSGAIISampler", "NSGAIIISampler"):
            args.setdefault("population_size", max(8, min(50, budget // 4)))
        return cls(seed=seed, **args)
    return make


#: name -> factory(seed, budget) of an Optuna sampler.
OPTUNA_SAMPLERS = {
    "tpe": _tpe(multivariate=True, startup_share=True),        # dse optimize's tpe
    "tpe-plain": _tpe(startup_share=True),
    "tpe-group": _tpe(multivariate=True, group=True, startup_share=True),
    "tpe-startup5": _tpe(multivariate=True, n_startup_trials=5),
    "tpe-liar": _tpe(multivariate=True, constant_liar=True, startup_share=True),
    "nsga2": _named("NSGAIISampler"),
    "nsga3": _named("NSGAIIISampler"),
    "qmc": _named("QMCSampler", qmc_type="sobol", scramble=True),
    "random": _named("RandomSampler"),
}
#: pymoo's algorithms (when pymoo is installed), on the level indices as integers.
PYMOO_ALGORITHMS = ("pymoo-nsga2", "pymoo-nsga3", "pymoo-smsemoa")
ALGORITHMS = ("auto",) + tuple(OPTUNA_SAMPLERS) + PYMOO_ALGORITHMS + ("random-numpy",)


def _run_optuna(table, factory, budget: int, seed: int, batch: int) -> list[int]:
    """Evaluated design numbers, in order, of an Optuna sampler on ``table``."""
    import optuna
    from optuna.distributions import CategoricalDistribution
    from optuna.trial import TrialState

    from ..optimize.proposers import round_seed
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    dists = {k: CategoricalDistribution(tuple(range(len(lv))))
             for k, lv in zip(table.keys, table.levels)}
    study = optuna.create_study(directions=["minimize"] * len(table.objectives))
    done: list[int] = []
    seen: set = set()
    proposals, round_no = 0, 0
    has_cons = any(s == "ok" and v > 0 for s, v in zip(table.status, table.violation))
    while len(done) < budget and proposals < MAX_PROPOSALS_PER_BUDGET * budget:
        study.sampler = factory(round_seed(seed, 0, round_no), budget)
        round_no += 1
        trials = [study.ask(dists) for _ in range(min(batch, budget - len(done)))]
        for trial in trials:
            proposals += 1
            k = table.index(tuple(trial.params[key] for key in table.keys))
            st = table.status[k]
            if st in ("dropped", "invalid", "failed"):
                if st == "failed" and k not in seen:
                    seen.add(k)
                    done.append(k)
                study.tell(trial, state=TrialState.FAIL)
                continue
            if k not in seen:
                seen.add(k)
                done.append(k)
            if has_cons:
                trial.set_constraint("c0", float(table.violation[k]))
            study.tell(trial, list(table.values[k]))
    return done[:budget]


def _run_auto(table, budget: int, seed: int, batch: int, **kw) -> list[int]:
    """Evaluated design numbers of the own proposer on ``table``."""
    from ..optimize.pareto_local import ParetoLocal

    def known(design):
        """The table's known values of a design (None: no point)."""
        k = table.index(design)
        return None if table.status[k] in ("dropped", "invalid") else table.known[k]
    from ..optimize.known import violation_predictor
    pv = violation_predictor(table.spec())
    predict = None if pv is None else (lambda des, objs: pv(
        {k: lv[i] for k, lv, i in zip(table.keys, table.levels, des)}, objs))
    from ..optimize.proposers import workload_seed
    prop = ParetoLocal([len(lv) for lv in table.levels], len(table.objectives), known,
                       workload_seed(seed, 0), budget, predict_violation=predict,
                       values=table.levels, **kw)
    def evaluate(des):
        """The table's values and violation of a design."""
        k = table.index(des)
        return table.values[k], table.violation[k]
    return [table.index(des) for des in prop.run(evaluate, budget, batch)]


def _pymoo_algorithm(name: str, n_obj: int, pop: int):
    """A pymoo algorithm on integer variables (level indices), by name."""
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.repair.rounding import RoundingRepair
    from pymoo.operators.sampling.rnd import IntegerRandomSampling
    ops = dict(sampling=IntegerRandomSampling(),
               crossover=SBX(prob=1.0, eta=3.0, vtype=float, repair=RoundingRepair()),
               mutation=PM(prob=1.0, eta=3.0, vtype=float, repair=RoundingRepair()),
               eliminate_duplicates=True)
    if name == "pymoo-nsga2":
        from pymoo.algorithms.moo.nsga2 import NSGA2
        return NSGA2(pop_size=pop, **ops)
    if name == "pymoo-smsemoa":
        from pymoo.algorithms.moo.sms import SMSEMOA
        return SMSEMOA(pop_size=pop, **ops)
    from pymoo.algorithms.moo.nsga3 import NSGA3
    from pymoo.util.ref_dirs import get_reference_directions
    dirs = get_reference_directions("das-dennis", n_obj, n_partitions=4 if n_obj > 3 else 6)
    return NSGA3(ref_dirs=dirs, pop_size=pop, **ops)


def _run_pymoo(table, name: str, budget: int, seed: int) -> list[int]:
    """Evaluated design numbers of a pymoo algorithm (ask/tell) on ``table``."""
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.problem import Problem
    from pymoo.problems.static import StaticProblem
    d = len(table.objectives)
    problem = Problem(n_var=len(table.levels), n_obj=d, n_ieq_constr=1, xl=0,
                      xu=np.array([len(lv) - 1 for lv in table.levels]), vtype=int)
    algo = _pymoo_algorithm(name, d, max(8, min(40, budget // 4)))
    algo.setup(problem, seed=seed, termination=("n_gen", 10 ** 6), verbose=False)
    done, seen = [], set()
    for _ in range(MAX_PROPOSALS_PER_BUDGET * budget):
        if len(done) >= budget:
            break
        pop = algo.ask()
        xs = np.asarray(pop.get("X")).round().astype(int)
        f = np.full((len(xs), d), 1e6)
        g = np.ones((len(xs), 1))
        for i, x in enumerate(xs):
            k = table.index(tuple(int(v) for v in x))
            if table.status[k] in ("ok", "failed") and k not in seen:
                seen.add(k)
                done.append(k)
            if table.status[k] == "ok":
                f[i] = _log(table.values[k])
                g[i, 0] = table.violation[k]
        Evaluator().eval(StaticProblem(problem, F=f, G=g), pop)
        algo.tell(infills=pop)
    return done[:budget]


def _run_random_numpy(table, budget: int, seed: int) -> list[int]:
    """A uniform sample without replacement of the designs that are points."""
    points = [k for k, s in enumerate(table.status) if s in ("ok", "failed")]
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0xBA5E]))
    return [points[int(i)] for i in rng.permutation(len(points))[:budget]]


def run_algorithm(table, algorithm: str, budget: int, seed: int, batch: int = 8,
                  **kw) -> list[int]:
    """The design numbers ``algorithm`` evaluates on ``table`` with ``budget``."""
    if algorithm == "auto":
        return _run_auto(table, budget, seed, batch, **kw)
    if algorithm == "random-numpy":
        return _run_random_numpy(table, budget, seed)
    if algorithm.startswith("pymoo-"):
        return _run_pymoo(table, algorithm, budget, seed)
    return _run_optuna(table, OPTUNA_SAMPLERS[algorithm], budget, seed, batch)


def _log(v) -> list:
    """A minimised objective vector on the log scale (``max`` ones stored negated)."""
    return [math.log10(x) if x > 0 else -math.log10(-x) for x in v]


def exhaustive(table) -> dict:
    """The exhaustive front of ``table`` on the log scale: ideal, nadir, hypervolume and
    the set of its designs' objective vectors."""
    from ..optimize.hypervolume import non_dominated, normalised_hypervolume
    feas = [k for k in range(table.size) if table.feasible(k)]
    vecs = [_log(table.values[k]) for k in feas]
    front = [vecs[i] for i in non_dominated(vecs)]
    d = len(table.objectives)
    ideal = [min(v[j] for v in front) for j in range(d)]
    nadir = [max(v[j] for v in front) for j in range(d)]
    return {"ideal": ideal, "nadir": nadir, "front": {tuple(v) for v in front},
            "hypervolume": normalised_hypervolume(front, ideal, nadir),
            "feasible": len(feas)}


def score(table, ex: dict, evaluated: list[int]) -> tuple[float, float]:
    """(hypervolume as a share of the exhaustive one, share of the front found)."""
    from ..optimize.hypervolume import non_dominated, normalised_hypervolume
    got = [_log(table.values[k]) for k in evaluated if table.feasible(k)]
    if not got:
        return 0.0, 0.0
    front = [got[i] for i in non_dominated(got)]
    hv = normalised_hypervolume(front, ex["ideal"], ex["nadir"])
    found = len({tuple(v) for v in got} & ex["front"]) / len(ex["front"])
    return (hv / ex["hypervolume"] if ex["hypervolume"] > 0 else 1.0), found
