"""``python -m dse.bench.optimize`` on a space small enough for the tests (the real figures,
on spaces of about 1,000 designs and more, are in docs/optimize.md)."""

from __future__ import annotations

import json

from dse.bench.optimize import main


def test_a_budget_of_the_whole_space_finds_the_exhaustive_front(tmp_path, capsys, small_search,
                                                                write_search):
    path = write_search(tmp_path, small_search)
    code = main(["--file", str(path), "--seeds", "2", "--fraction", "1.0", "--json",
                 "--cache", str(tmp_path / "cache"), "--algorithm", "auto",
                 "--algorithm", "random"])
    out = json.loads(capsys.readouterr().out)
    (r,) = out["spaces"]
    assert (r["points"], r["workload"], r["objectives"]) == (24, 0, ["frame_time_s",
                                                                    "cost.vcp_nodes"])
    (b,) = r["budgets"]
    assert b["budget"] == 24 and b["random"]["median"] == b["random"]["p90"] == 1.0
    for algo in ("auto", "random"):
        run = b["runs"][algo]
        assert [s["evaluations"] for s in run["per_seed"]] == [24, 24]
        assert run["median"] == 1.0 and run["front_found_median"] == 1.0
        # Random search's 90th percentile is the whole front: reaching it meets the target.
        assert run["meets_target"]
    assert code == 0
    assert list((tmp_path / "cache").glob("*.json"))        # the lookup table, cached


def test_a_space_that_cannot_be_enumerated_is_refused(tmp_path, capsys, replace_once,
                                                      small_search, write_search):
    text = replace_once(small_search, "{choices: [25, 50, 100]}", "{low: 25, high: 100}")
    path = write_search(tmp_path, text)
    assert main(["--file", str(path), "--seeds", "1", "--no-cache"]) == 2
    err = capsys.readouterr().err
    assert "parameters.memory.cycle_ns" in err and "to be enumerated" in err
