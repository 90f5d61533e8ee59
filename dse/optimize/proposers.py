"""The search's proposers: what designs to evaluate next, from the trial history and a seed.

Both kinds take the same three calls from the search loop (:mod:`dse.optimize.engine`):
``replay`` (a logged trial, when a search resumes), ``ask`` (a round of proposals)
and ``tell`` (a proposal's outcome).  Their state is the trial history alone, so a
search rebuilt from its trial log proposes what the uninterrupted one did.

* :class:`OptunaProposer`: an Optuna sampler (``tpe``: multivariate TPE with
  max(10, budget / 10) random start-up trials; ``random``) on an in-memory study,
  re-seeded every round.
* :class:`GridProposer`: Pareto local search on the finite grid of the space
  (:mod:`dse.optimize.pareto_local`), told which designs a parameter constraint drops
  (they are never proposed) and what it knows of a design before evaluating it
  (:mod:`dse.optimize.known`).
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..errors import InputError
from ..sweep.spec import resolve_point
from .known import known_values, violation_predictor

__all__ = ["OptunaProposer", "GridProposer", "make_proposer", "algorithm_of", "round_seed",
           "typed",
           "workload_seed"]


def round_seed(seed: int, workload: int, round_no: int) -> int:
    """The sampler's seed for one round of one workload, from the search's seed."""
    return int(np.random.SeedSequence([seed, workload, round_no]).generate_state(1)[0])


def workload_seed(seed: int, workload: int) -> int:
    """The Pareto local search's seed for one workload, from the search's seed."""
    return int(np.random.SeedSequence([seed, workload]).generate_state(1)[0])


def typed(params: dict) -> dict:
    """Parameter values as their config keys want them (a float key gets a float)."""
    from ..config.keys import leaf_kind, machine_leaf
    out = {}
    for k, v in params.items():
        kind = leaf_kind(machine_leaf(k))
        if kind == "float" and isinstance(v, int) and not isinstance(v, bool):
            v = float(v)
        out[k] = v
    return out


def algorithm_of(spec) -> str:
    """The algorithm a search runs: ``auto`` is ``pareto-local`` on a finite grid,
    ``tpe`` otherwise."""
    algo = spec.config.algorithm
    if algo == "auto":
        return "pareto-local" if spec.config.levels() is not None else "tpe"
    if algo == "pareto-local" and spec.config.levels() is None:
        raise InputError("needs a finite space: every parameter a list of choices or a "
                         "whole-number range of at most 64 values", source=spec.source,
                         key="algorithm", value=algo, fix="use algorithm: auto or tpe")
    return algo


def _distributions(spec) -> dict:
    """The Optuna distribution of each parameter (categorical, int or float, log or
    not), by key."""
    import optuna.distributions as d
    out = {}
    for key, p in spec.config.parameters.items():
        if p.choices is not None:
            out[key] = d.CategoricalDistribution(tuple(p.choices))
        elif p.integer:
            out[key] = d.IntDistribution(int(p.low), int(p.high), log=p.log)
        else:
            out[key] = d.FloatDistribution(float(p.low), float(p.high), log=p.log)
    return out


class OptunaProposer:
    """An Optuna sampler on an in-memory study (see the module docstring)."""

    def __init__(self, spec, workload: int, algorithm: str) -> None:
        """An empty study of ``spec``'s objectives for workload number ``workload``."""
        import optuna
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self.spec, self.workload, self.algorithm = spec, workload, algorithm
        self.dists = _distributions(spec)
        self.study = optuna.create_study(directions=["minimize"] * len(spec.objectives))
        self._trials: dict = {}

    def _sampler(self, seed: int):
        """The round's sampler."""
        import optuna
        if self.algorithm == "random":
            return optuna.samplers.RandomSampler(seed=seed)
        # Constraint violations reach TPE through Trial.set_constraint (Optuna >= 5).
        return optuna.samplers.TPESampler(seed=seed, multivariate=True,
                                          n_startup_trials=max(10, self.spec.config.budget // 10))

    def _constraints(self, cons) -> Optional[dict]:
        """The violations as Optuna constraints (``c0``, ...); None without result
        constraints."""
        if not self.spec.result_constraints:
            return None
        return {f"c{k}": float(v) for k, v in enumerate(cons)}

    def replay(self, params: dict, state: str, vals, cons) -> None:
        """A logged trial again: its values, or failed."""
        from optuna.trial import TrialState, create_trial
        if state == "complete" and vals is not None:
            self.study.add_trial(create_trial(params=params, distributions=self.dists,
                                              values=vals,
                                              constraints=self._constraints(cons)))
        else:
            self.study.add_trial(create_trial(state=TrialState.FAIL, params=params,
                                              distributions=self.dists))

    def ask(self, round_no: int, want: int) -> list[tuple[int, dict]]:
        """``want`` proposals: (trial number, parameters)."""
        self.study.sampler = self._sampler(round_seed(self.spec.config.seed, self.workload,
                                                      round_no))
        out = []
        for _ in range(want):
            trial = self.study.ask(self.dists)
            self._trials[trial.number] = trial
            out.append((trial.number, {k: trial.params[k] for k in self.dists}))
        return out

    def tell(self, number: int, params: dict, state: str, vals, cons) -> None:
        """The outcome of proposal ``number``."""
        from optuna.trial import TrialState
        trial = self._trials.pop(number)
        if state != "complete" or vals is None:
            self.study.tell(trial, state=TrialState.FAIL)
            return
        for key, v in (self._constraints(cons) or {}).items():
            trial.set_constraint(key, v)
        self.study.tell(trial, vals)


class GridProposer:
    """Pareto local search on the space's grid (see the module docstring)."""

    def __init__(self, spec, workload) -> None:
        """A proposer for workload entry ``workload`` of ``spec`` (a finite grid)."""
        from .pareto_local import ParetoLocal
        self.spec, self.w = spec, workload
        self.keys = list(spec.config.parameters)
        self.levels = spec.config.levels()
        self._index = [{repr(v): i for i, v in enumerate(lv)} for lv in self.levels]
        self.excluded = 0
        self.first_invalid = ""
        seed = workload_seed(spec.config.seed, workload.index)
        pv = violation_predictor(spec)
        predict = None if pv is None else (lambda des, objs: pv(self.params(des), objs))
        self.pl = ParetoLocal([len(lv) for lv in self.levels], len(spec.objectives),
                              self._known, seed, spec.config.budget,
                              predict_violation=predict, values=self.levels)
        self._number = 0

    def params(self, design: tuple) -> dict:
        """The parameter values of a design (level indices)."""
        return {k: lv[i] for k, lv, i in zip(self.keys, self.levels, design)}

    def design(self, params: dict) -> Optional[tuple]:
        """The design of logged parameter values (None when one is not a level)."""
        out = []
        for k, idx in zip(self.keys, self._index):
            i = idx.get(repr(params.get(k)))
            if i is None:
                v = params.get(k)
                i = idx.get(repr(float(v))) if isinstance(v, int) else None
            if i is None:
                return None
            out.append(i)
        return tuple(out)

    def _known(self, design: tuple) -> Optional[list]:
        """The known objective values of a design, or None when a parameter constraint
        drops it or it is no valid machine (then it is never proposed)."""
        try:
            p = resolve_point(self.spec.sweep, 0, typed(self.params(design)), self.w)
        except InputError as exc:
            self.first_invalid = self.first_invalid or str(exc)
            p = None
        if p is None:
            self.excluded += 1
            return None
        return known_values(self.spec.objectives, self.spec.leaves, p)

    def replay(self, params: dict, state: str, vals, cons) -> None:
        """A logged trial again."""
        self.tell(self._number, params, state, vals, cons)

    def ask(self, round_no: int, want: int) -> list[tuple[int, dict]]:
        """Up to ``want`` proposals (none when every design is evaluated)."""
        out = []
        for des in self.pl.propose(round_no, want):
            out.append((self._number + len(out), self.params(des)))
        return out

    def tell(self, number: int, params: dict, state: str, vals, cons) -> None:
        """The outcome of proposal ``number``."""
        self._number = max(self._number, number + 1)
        des = self.design(params)
        if des is None:
            return
        if state == "complete":
            self.pl.observe(des, vals, max(cons) if vals is not None and cons else
                            (0.0 if vals is not None else 1.0))
        else:
            self.pl.exclude(des)


def make_proposer(spec, workload):
    """The proposer of ``spec``'s algorithm for a workload entry."""
    algo = algorithm_of(spec)
    if algo == "pareto-local":
        return GridProposer(spec, workload)
    return OptunaProposer(spec, workload.index, algo)
