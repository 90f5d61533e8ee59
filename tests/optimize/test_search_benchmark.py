"""``python -m dse.bench.optimize`` on a space small enough for the tests (the real figures,
on spaces of 2,000+ designs, are in docs/optimize.md)."""

from __future__ import annotations

import json

from dse.bench.optimize import main


def test_a_search_given_the_whole_space_finds_the_exhaustive_front(tmp_path, capsys, replace_once,
                                                                   small_search, write_search):
    text = replace_once(small_search, "{low: 1, high: 2, integer: true}", "{choices: [1, 2]}")
    path = write_search(tmp_path, text)
    code = main(["--file", str(path), "--seeds", "1", "--fraction", "1.0", "--json"])
    out = json.loads(capsys.readouterr().out)
    (r,) = out["spaces"]
    assert (r["points"], r["budget"], r["workload"]) == (24, 24, "standard")
    for algo in ("auto", "random"):
        run = r["runs"][algo]
        assert run["per_seed"][0]["evaluations"] == 24
        assert run["log"]["median_ratio"] == 1.0 and run["front_found_median"] == 1.0
    # Equal to random search is not beating it: the benchmark says so in its exit status.
    assert r["meets_99"] and not r["beats_random"] and code == 1


def test_a_space_that_cannot_be_enumerated_is_refused(tmp_path, capsys, small_search, write_search):
    path = write_search(tmp_path, small_search)          # vcp.node_pipeline_stages is a range
    assert main(["--file", str(path), "--seeds", "1"]) == 2
    err = capsys.readouterr().err
    assert "parameters.vcp.node_pipeline_stages" in err and "to be enumerated" in err
