"""Pareto local search on a finite grid (:mod:`dse.optimize.pareto_local`), on hand-made
grids whose fronts are worked out by hand."""

from __future__ import annotations

import math

import pytest

from dse.optimize.pareto_local import ParetoLocal


def _run(pl: ParetoLocal, evaluate, budget: int) -> list:
    """The designs ``pl`` evaluates, in order, in rounds of 4."""
    return pl.run(evaluate, budget, batch=4)


def _trade_off(design):
    """A = x (known before evaluation), B = 10 - 2x + y (told by the evaluation)."""
    x, y = design
    return [float(x), float(10 - 2 * x + y)], 0.0


def _known_trade_off(design):
    """A is a parameter of the design; x + y > 6 is dropped by a parameter constraint."""
    x, y = design
    return None if x + y > 6 else [float(x), None]


@pytest.mark.parametrize("seed", range(6))
def test_it_finds_the_hand_worked_front_with_ten_of_twenty_two_designs(seed):
    # By hand: on the 5 x 5 grid, B is least at y = 0 for every x, and A = x trades
    # against B = 10 - 2x: the front is (x, 0) for x = 0..4, five designs.  Three designs
    # (x + y > 6: (3, 4), (4, 3), (4, 4)) are dropped, 22 remain.  A random sample of 10
    # holds all five with probability C(17, 5) / C(22, 10) = 6188 / 646646, under 1 %.
    pl = ParetoLocal([5, 5], 2, _known_trade_off, seed=seed, budget=10)
    got = _run(pl, _trade_off, 10)
    assert len(got) == len(set(got)) == 10
    assert {(x, 0) for x in range(5)} <= set(got)
    assert not {(3, 4), (4, 3), (4, 4)} & set(got)
    assert math.comb(17, 5) / math.comb(22, 10) < 0.01


def test_dropped_designs_are_never_proposed_and_the_grid_runs_dry():
    pl = ParetoLocal([5, 5], 2, _known_trade_off, seed=0, budget=40)
    got = _run(pl, _trade_off, 40)
    # Every one of the 22 designs that are points, once; then nothing more to propose.
    assert sorted(got) == sorted((x, y) for x in range(5) for y in range(5) if x + y <= 6)
    assert pl.propose(99, 4) == []


def test_the_same_observations_and_seed_give_the_same_proposals():
    a = ParetoLocal([5, 5], 2, _known_trade_off, seed=7, budget=12)
    first = _run(a, _trade_off, 12)
    b = ParetoLocal([5, 5], 2, _known_trade_off, seed=7, budget=12)
    for d in first[:8]:                 # a resumed search: the log replayed, then on
        b.observe(d, *_trade_off(d))
    assert b.propose(2, 4) == first[8:12]


def _beyond_boundary(design):
    """B = 20 - 2x - y, least at large y, but y >= 4 misses a result constraint."""
    x, y = design
    return [float(x), float(20 - 2 * x - y)], float(max(0, y - 3))


def test_a_failed_result_constraint_steers_proposals_away_from_that_region():
    # By hand: the feasible front is (x, 3) for x = 0..5 (B least at the largest feasible
    # y); the designs with y >= 4 look better on B but miss the constraint.
    told, hidden = 0, 0
    for seed in range(6):
        pl = ParetoLocal([6, 6], 2, lambda d: [float(d[0]), None], seed=seed, budget=16)
        got = _run(pl, _beyond_boundary, 16)
        told += sum(y >= 4 for _x, y in got[pl.start:])
        blind = ParetoLocal([6, 6], 2, lambda d: [float(d[0]), None], seed=seed, budget=16)
        got_blind = _run(blind, lambda d: (_beyond_boundary(d)[0], 0.0), 16)
        hidden += sum(y >= 4 for _x, y in got_blind[blind.start:])
        assert len({(x, 3) for x in range(6)} & set(got)) >= 4
    # Told the violations, it proposes far fewer infeasible designs than when they are
    # hidden from it (then y >= 4 is where B is best, and it goes there).
    assert told <= hidden / 2, (told, hidden)


def test_a_predicted_violation_keeps_it_out_of_the_region_from_the_start():
    # The constraint reads an objective (B <= 12): predicted from the model of B.
    def evaluate(d):
        values, _ = _trade_off(d)
        return values, max(0.0, values[1] - 12) / 12

    def predict(design, objectives):
        return max(0.0, objectives[1] - 12) / 12
    pl = ParetoLocal([5, 5], 2, _known_trade_off, seed=0, budget=12,
                     predict_violation=predict)
    got = _run(pl, evaluate, 12)
    guided = got[pl.start:]
    # B = 10 - 2x + y <= 12 holds where y <= 2 + 2x; the guided proposals keep to it.
    assert all(y <= 2 + 2 * x for x, y in guided), guided
