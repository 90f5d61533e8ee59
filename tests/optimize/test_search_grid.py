"""``algorithm: auto`` on a finite space (Pareto local search): parameter constraints cost
no evaluation, the benchmark's lookup-table runs are the search's own, and screening."""

from __future__ import annotations

import json

import pytest
import yaml

from dse.errors import InputError
from dse.optimize import load_search, run_search

DROP = '["frame_time_s <= 0.05", "vmu.nodes * memory.cycle_ns >= 400"]'


def test_a_parameter_constraint_costs_no_evaluation_and_is_never_proposed(
        tmp_path, replace_once, small_search, write_search):
    text = replace_once(small_search, '["frame_time_s <= 0.05"]', DROP)
    # By hand: nodes x cycle < 400 for (25 ns, 4), (25 ns, 8) and (50 ns, 4), each with 1
    # or 2 pipeline stages: 6 of the 24 designs are dropped, 18 remain.
    for algorithm, dropped_proposals in (("auto", 0), ("tpe", None)):
        path = write_search(tmp_path, replace_once(text, "budget: 12",
                                                   f"budget: 12\nalgorithm: {algorithm}"),
                            f"{algorithm}.yaml")
        s = run_search(path, tmp_path / algorithm, jobs=1, progress=False)
        (w,) = s.workloads
        assert s.evaluated_now == len(w.evaluations) == 12
        for e in w.evaluations:
            assert e.parameters["vmu.nodes"] * e.parameters["memory.cycle_ns"] >= 400
        if algorithm == "auto":
            assert w.algorithm == "pareto-local"
            assert w.excluded == 6 and w.dropped == dropped_proposals
            assert w.proposals == 12 and w.repeats == 0
        else:
            assert w.algorithm == "tpe" and w.proposals == 12 + w.dropped + w.repeats
    front = json.loads((tmp_path / "auto" / "front.json").read_text())
    assert front["workloads"][0]["algorithm"] == "pareto-local"


def test_the_benchmark_tables_run_the_search_s_own_proposals(tmp_path, small_search,
                                                             write_search):
    from dse.bench.optimize_runs import run_algorithm
    from dse.bench.optimize_table import build_table
    path = write_search(tmp_path, small_search)
    s = run_search(path, tmp_path / "o", jobs=1, progress=False)
    table = build_table(yaml.safe_load(small_search), "small")
    got = run_algorithm(table, "auto", 12, seed=3, batch=4)
    keys = table.keys
    engine = [table.index(tuple(table.levels[j].index(e.parameters[k])
                                for j, k in enumerate(keys)))
              for e in s.workloads[0].evaluations]
    assert got == engine


def _front_pairs(out) -> list:
    front = json.loads((out / "front.json").read_text())["workloads"][0]
    return front, sorted((p["objectives"]["frame_time_s"], p["objectives"]["cost.vcp_nodes"])
                         for p in front["front"])


def _exhaustive(tmp_path, text, write_search) -> list:
    """The exhaustive front of a search's space: the whole space as its budget."""
    full = write_search(tmp_path, text.replace("budget: 12", "budget: 24"), "full.yaml")
    run_search(full, tmp_path / "full", jobs=1, progress=False)
    return _front_pairs(tmp_path / "full")[1]


@pytest.mark.parametrize("screen,culling", [("vector", True), ("analytic", False)])
def test_an_exact_screen_gives_the_exact_front_and_spends_no_budget(
        tmp_path, replace_once, small_search, write_search, screen, culling):
    text = replace_once(small_search, "seed: 3", f"seed: 3\nscreen: {screen}")
    text = replace_once(text, "fidelity: analytic", "fidelity: vector")
    text = replace_once(text, "  volume.n: 32", f"  volume.n: 32\n  rdp.culling: {str(culling).lower()}")
    s = run_search(write_search(tmp_path, text), tmp_path / "o", jobs=1, progress=False)
    (w,) = s.workloads
    assert w.evaluations == [] and s.evaluated_now == 0 and s.screened_now == 24
    front, got = _front_pairs(tmp_path / "o")
    assert front["front_exact"] is True and front["evaluations"] == 0
    assert front["screen"] == {"tier": screen, "designs": 24, "timed": 24, "exact": 24,
                               "sampled": False, "evaluated": 0}
    # The oracle: every design timed by the search itself at its fidelity (vector, exact).
    assert got == _exhaustive(tmp_path, replace_once(text, f"screen: {screen}\n", ""),
                              write_search)
    # A rerun times nothing again and writes the same files.
    first = (tmp_path / "o" / "front.json").read_bytes()
    again = run_search(write_search(tmp_path, text), tmp_path / "o", jobs=1, progress=False)
    assert again.screened_now == again.evaluated_now == 0
    assert (tmp_path / "o" / "front.json").read_bytes() == first


def test_an_inexact_screen_spends_the_budget_on_its_best_ranked_designs(
        tmp_path, replace_once, small_search, write_search):
    # With culling the analytic tier is a bound, not exact (error_bound_s null), on every
    # design: the 12 of the budget go to the designs it ranks best, at the search's tier.
    text = replace_once(small_search, "seed: 3", "seed: 3\nscreen: analytic")
    text = replace_once(text, "fidelity: analytic", "fidelity: vector")
    s = run_search(write_search(tmp_path, text), tmp_path / "o", jobs=1, progress=False)
    (w,) = s.workloads
    assert s.screened_now == 24 and s.evaluated_now == len(w.evaluations) == 12
    front, got = _front_pairs(tmp_path / "o")
    assert front["front_exact"] is False and front["screen"]["exact"] == 0
    exhaustive = _exhaustive(tmp_path, replace_once(text, "screen: analytic\n", ""),
                             write_search)
    # The screen's bound ranks well here: the front found is the exhaustive one.
    assert got == exhaustive


@pytest.mark.parametrize("add,key,rule", [
    ("screen: event", "screen", "must be one of"),
    ("screen: [analytic]", "screen", "must be one of"),
    ("screen_samples: 50", "screen_samples", "goes with screen"),
    ("screen: analytic\nscreen_samples: 50", "screen_samples", "not a finite grid"),
    ("screen: analytic\nscreen_samples: 0", "screen_samples", ">= 1"),
])
def test_bad_screen_keys_name_file_key_value_and_rule(tmp_path, small_search, write_search,
                                                      add, key, rule):
    path = write_search(tmp_path, small_search + add + "\n")
    with pytest.raises(InputError) as info:
        load_search(path)
    assert info.value.source == str(path) and info.value.key == key, str(info.value)
    assert rule in str(info.value)


def test_a_screen_cannot_rank_on_an_image_and_pareto_local_needs_a_grid(
        tmp_path, models_dir, replace_once, small_search, write_search):
    text = replace_once(small_search, "scenes: [standard]",
                        f"scenes: [{models_dir / 'scenes' / 'sphere.yaml'}]")
    text = replace_once(text, "cost.vcp_nodes: min", "psnr_db: max")
    with pytest.raises(InputError) as info:
        load_search(write_search(tmp_path, text + "screen: vector\n"))
    assert info.value.key == "screen" and "image" in str(info.value)
    ranged = replace_once(small_search, "{choices: [25, 50, 100]}", "{low: 25, high: 100}")
    with pytest.raises(InputError) as info:
        run_search(write_search(tmp_path, ranged + "algorithm: pareto-local\n", "r.yaml"),
                   tmp_path / "r", jobs=1, progress=False)
    assert info.value.key == "algorithm" and "finite" in str(info.value)
    assert not (tmp_path / "r").exists()


def test_a_space_that_is_no_grid_is_screened_on_a_stated_sample(tmp_path, replace_once,
                                                                 small_search, write_search):
    text = replace_once(small_search, "{choices: [25, 50, 100]}", "{low: 25, high: 100}")
    text = replace_once(text, "fidelity: analytic", "fidelity: vector")
    s = run_search(write_search(tmp_path, text + "screen: vector\nscreen_samples: 6\n"),
                   tmp_path / "o", jobs=1, progress=False)
    front, _ = _front_pairs(tmp_path / "o")
    # Six designs drawn with the seed, timed exactly; a sample never proves a front exact.
    assert s.screened_now == 6 and s.evaluated_now == 0
    assert front["screen"]["designs"] == 6 and front["screen"]["sampled"] is True
    assert front["front_exact"] is False and front["front"]
    cycles = {p["parameters"]["memory.cycle_ns"] for p in front["front"]}
    assert all(25 <= c <= 100 for c in cycles)
