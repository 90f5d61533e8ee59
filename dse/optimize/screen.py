"""Screening (``screen: analytic | vector``): time the whole space with a cheap tier first.

Per workload:

1. every design of a finite space (or, of a space that is not a finite grid,
   ``screen_samples`` designs drawn with the search's seed) is resolved and timed with
   the screen's tier, stored as a point of that tier (so a rerun times none again),
   counted apart from the budget;
2. a design whose screen result is exact (the tier's ``error_bound_s`` is 0) is known:
   it goes on the front's side as it is;
3. the budget is spent, at the search's fidelity, on the designs whose screen result
   is not exact, best first by the screen's ranking (non-dominated sorting of the
   feasible ones, then the infeasible by how far they miss);
4. the front is exact when every design of a finite space is known exactly (screen
   exact, or evaluated): then with a screen exact everywhere no budget is spent.

Everything here is a pure function of the search file and its seed, so a rerun
resumes by finding the stored points.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from ..config.search import DEFAULT_SCREEN_SAMPLES
from ..errors import InputError
from ..sweep.point import ChunkContext
from ..sweep.spec import resolve_point
from .fields import value_of
from .pareto_local import _non_dominated
from .proposers import typed

__all__ = ["run_screen", "screen_designs", "screen_ranking"]


def screen_designs(spec, workload_index: int) -> list[dict]:
    """The designs a screen times: every design of a finite space (in grid order), or a
    seeded sample of ``screen_samples`` designs of one that is not finite."""
    cfg = spec.config
    levels = cfg.levels()
    keys = list(cfg.parameters)
    if levels is not None:
        return [dict(zip(keys, combo)) for combo in itertools.product(*levels)]
    rng = np.random.default_rng(np.random.SeedSequence([cfg.seed, workload_index, 0x5C]))
    out = []
    for _ in range(cfg.screen_samples or DEFAULT_SCREEN_SAMPLES):
        d = {}
        for k, p in cfg.parameters.items():
            if p.choices is not None:
                d[k] = p.choices[int(rng.integers(len(p.choices)))]
                continue
            u = rng.random()
            x = float(np.exp(np.log(p.low) + u * (np.log(p.high) - np.log(p.low)))) \
                if p.log else p.low + u * (p.high - p.low)
            d[k] = int(min(max(round(x), p.low), p.high)) if p.integer else x
        out.append(d)
    return out


def _peel(v: np.ndarray) -> np.ndarray:
    """Non-dominated sorting rank (0 = the front) of every row of ``v`` (minimised)."""
    rank = np.full(len(v), -1)
    left = np.arange(len(v))
    r = 0
    while len(left):
        keep = _non_dominated(v[left])
        rank[left[keep]] = r
        left = left[~keep]
        r += 1
    return rank


def screen_ranking(results: list) -> list[int]:
    """Positions of ``results`` ((values or None, violation) each) best first: the
    feasible by non-dominated rank, then the infeasible by violation, then the failed;
    ties in input order."""
    feas = [i for i, (v, c) in enumerate(results) if v is not None and c == 0]
    ranks = _peel(np.array([results[i][0] for i in feas], dtype=float)) if feas else []
    order = [feas[j] for j in sorted(range(len(feas)), key=lambda j: (ranks[j], feas[j]))]
    infeas = sorted((i for i, (v, c) in enumerate(results) if v is not None and c > 0),
                    key=lambda i: (results[i][1], i))
    failed = [i for i, (v, _c) in enumerate(results) if v is None]
    return order + infeas + failed


def _exact(row: dict, leaves) -> bool:
    """True when a stored screen result is exact (done, error bound 0)."""
    if row["status"] != "done":
        return False
    try:
        return value_of(row, "error_bound_s", leaves) == 0
    except KeyError:
        return False


def _resolve_all(search, sweep, w, designs: list[dict]):
    """(params, planned point) of each design that is a point, and the counts of those a
    parameter constraint drops and that are no valid machine; indices from the search's
    offset."""
    planned, dropped, invalid = [], 0, 0
    for k, params in enumerate(designs):
        try:
            p = resolve_point(sweep, search.base + search.offset + k, typed(params), w)
        except InputError:
            invalid += 1
            continue
        if p is None:
            dropped += 1
        else:
            planned.append((params, p))
    search.offset += len(designs)
    return planned, dropped, invalid


def _stored_rows(search, planned, evaluate) -> dict:
    """The stored rows of ``planned`` points, evaluating (``evaluate(points)``) those the
    store lacks."""
    rows = search._rows([p.config_hash for _, p in planned])
    new, hashes = [], set()
    for _, p in planned:
        if p.config_hash not in rows and p.config_hash not in hashes:
            new.append(p)
            hashes.add(p.config_hash)
    if new:
        evaluate(new)
        rows.update(search._rows([p.config_hash for p in new]))
    return rows


def run_screen(search, w, res) -> None:
    """Screen workload ``w`` and spend its budget (see the module docstring); fills
    ``res`` (an engine WorkloadResult)."""
    from .engine import Evaluation
    spec, cfg = search.spec, search.spec.config
    sweep = dataclasses.replace(spec.sweep, fidelity=cfg.screen, outputs=("timing",))
    ctx = ChunkContext(cfg.screen, ("timing",), spec.sweep.scenes)
    designs = screen_designs(spec, w.index)
    planned, dropped, invalid = _resolve_all(search, sweep, w, designs)
    if not planned:
        raise InputError(f"no design screened for workload {res.label} is a valid machine "
                         "that meets the parameter constraints", source=spec.source,
                         key="parameters")
    rows = _stored_rows(search, planned,
                        lambda pts: search._evaluate(pts, sweep, ctx, screen=True))
    judged = [search._judge(rows[p.config_hash]) for _, p in planned]
    exact = [_exact(rows[p.config_hash], spec.leaves) for _, p in planned]
    results = [(v, max(c) if v is not None else 1.0) for v, c in judged]
    order = [i for i in screen_ranking(results) if not exact[i]][:cfg.budget]
    # The budget: the best-ranked designs the screen does not know exactly.
    chosen = [planned[i][0] for i in order]
    full, _d, _i = _resolve_all(search, spec.sweep, w, chosen)
    full_rows = _stored_rows(search, full, search._evaluate)
    for params, p in full:
        vals, cons = search._judge(full_rows[p.config_hash])
        res.evaluations.append(_evaluation(Evaluation, spec, full_rows[p.config_hash],
                                           params, vals, cons))
    taken = set(order)
    for i, (params, p) in enumerate(planned):
        if exact[i] and i not in taken:
            vals, cons = judged[i]
            res.screened.append(_evaluation(Evaluation, spec, rows[p.config_hash], params,
                                            vals, cons))
    res.proposals = len(designs)
    res.dropped, res.invalid = dropped, invalid
    res.front_exact = cfg.levels() is not None and all(
        exact[i] or i in taken for i in range(len(planned)))
    res.screen = {"tier": cfg.screen, "designs": len(designs), "timed": len(planned),
                  "exact": int(sum(exact)), "sampled": cfg.levels() is None,
                  "evaluated": len(res.evaluations)}


def _evaluation(cls, spec, row, params, vals, cons):
    """An engine Evaluation of a stored row judged (``vals``, ``cons``)."""
    objs = None if vals is None else {
        o.name: (-v if o.sense == "max" else v) for o, v in zip(spec.objectives, vals)}
    return cls(row["point_index"], row["config_hash"], dict(params), objs,
               0.0 if vals is None else max(cons), False)
