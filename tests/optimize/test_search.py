"""``dse optimize``: strict files, a deterministic and resumable search on the sweep store."""

from __future__ import annotations

import json

import pytest

from dse.cli import main
from dse.errors import InputError
from dse.optimize import load_search, run_search
from dse.optimize.hypervolume import hypervolume, non_dominated, normalised_hypervolume
from dse.sweep.run import run_sweep


@pytest.mark.parametrize("old,new,key,rule", [
    ("budget: 12", "budget: 12\nbudgte: 3", "budgte", "unknown key"),
    ("budget: 12", "budget: twelve", "budget", "must be an integer"),
    ("seed: 3", "seed: -1", "seed", ">= 0"),
    ('["frame_time_s <= 0.05"]', '["frame_time_s <= "]', "constraints[0]", "not a valid"),
    ('["frame_time_s <= 0.05"]', '["frame_tim_s <= 0.05"]', "constraints[0]",
     "did you mean frame_time_s"),
    ("cost.vcp_nodes: min", "cost.vcp_node: min", "objectives.cost.vcp_node",
     "did you mean cost.vcp_nodes"),
    ("cost.vcp_nodes: min", "cost.vcp_nodes: minimise", "objectives.cost.vcp_nodes",
     "must be one of"),
    ("vmu.nodes: {choices", "vmu.nodez: {choices", "parameters.vmu.nodez",
     "not a machine config key"),
    ("{choices: [4, 8, 16, 32]}", "{choices: [4, 8.5]}", "parameters.vmu.nodes.choices[1]",
     "whole number"),
    ("{low: 1, high: 2, integer: true}", "{low: 1, high: 2}",
     "parameters.vcp.node_pipeline_stages.integer", "must be true"),
    ("{low: 1, high: 2, integer: true}", "{low: 2, high: 1, integer: true}",
     "parameters.vcp.node_pipeline_stages.high", "must be > low"),
    ("{low: 1, high: 2, integer: true}", "[1, 2]", "parameters.vcp.node_pipeline_stages",
     "must be a mapping"),
    ("algorithm", "algorithm", "", ""),
    ("  volume.n: 32", "  volume.n: vmu.nodes", "derived.volume.n", "whose workload follows it"),
    ("cost.vcp_nodes: min", "bottleneck: min", "objectives.bottleneck", "must be a number"),
])
def test_a_bad_search_file_names_file_key_value_and_rule(tmp_path, old, new, key, rule,
                                                         replace_once, small_search, write_search):
    text = small_search + ("algorithm: annealing\n" if old == "algorithm" else "")
    if old == "algorithm":
        key, rule = "algorithm", "must be one of"
    else:
        text = replace_once(text, old, new)
    path = write_search(tmp_path, text)
    with pytest.raises(InputError) as info:
        load_search(path)
    err = info.value
    assert err.source == str(path) and err.key == key and rule in str(err), str(err)
    # The command line says the same in one line, exit status 2, nothing written.
    assert main(["optimize", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert not (tmp_path / "out").exists()


def test_a_result_constraint_on_psnr_asks_for_images_and_a_parameter_one_does_not(
        tmp_path, models_dir, replace_once, small_search, write_search):
    plain = load_search(write_search(tmp_path, small_search))
    assert plain.outputs == ("timing",) and len(plain.result_constraints) == 1
    text = replace_once(small_search, '["frame_time_s <= 0.05"]',
                        '["vmu.nodes >= 8", "psnr_db >= 30"]')
    # The standard view has no voxels: an image cannot be rendered of it.
    with pytest.raises(InputError) as info:
        load_search(write_search(tmp_path, text, "std.yaml"))
    assert info.value.key == "constraints[1]" and "no voxels to render" in str(info.value)
    mixed = write_search(tmp_path, replace_once(text, "scenes: [standard]",
                                      f"scenes: [{models_dir / 'scenes' / 'sphere.yaml'}]"),
                   "m.yaml")
    spec = load_search(mixed)
    assert spec.outputs == ("timing", "image_error")
    assert [i for i, _ in spec.result_constraints] == [1]
    assert spec.param_constraint_index == (0,)


def test_hypervolume_by_hand():
    # Two points (1, 3) and (2, 1) under the reference (4, 4): boxes 3x1 and 2x3, which
    # overlap in 2x1: 3 + 6 - 2 = 7.
    assert hypervolume([(1, 3), (2, 1)], (4, 4)) == pytest.approx(7.0)
    # A dominated point adds nothing; one outside the reference neither.
    assert hypervolume([(1, 3), (2, 1), (3, 3), (5, 0)], (4, 4)) == pytest.approx(7.0)
    # Three objectives: one point (0,0,0) under (1, 2, 3) is the box 6.
    assert hypervolume([(0, 0, 0)], (1, 2, 3)) == pytest.approx(6.0)
    # Two boxes in 3-D, (0,0,1) and (1,1,0) under (2,2,2): 2*2*1 = 4 and 1*1*2 = 2,
    # overlapping in 1*1*1: 5.
    assert hypervolume([(0, 0, 1), (1, 1, 0)], (2, 2, 2)) == pytest.approx(5.0)
    assert non_dominated([(1, 3), (2, 1), (3, 3), (1, 3)]) == [0, 1]
    # Normalised: ideal and nadir map to 0 and 1, reference 1.1 -> the ideal alone is 1.21.
    assert normalised_hypervolume([(1, 1)], (1, 1), (5, 9)) == pytest.approx(1.21)


def _front(out):
    return json.loads((out / "front.json").read_text())


def test_the_same_seed_gives_the_same_files_and_the_front_is_the_exhaustive_one(
        tmp_path, replace_once, search_grid, small_search, write_search, write_sweep):
    path = write_search(tmp_path, small_search)
    a = run_search(path, tmp_path / "a", jobs=1, progress=False)
    run_search(path, tmp_path / "b", jobs=1, progress=False)
    for name in ("front.json", "history.json"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    w = a.workloads[0]
    assert len(w.evaluations) == 12 and a.evaluated_now == 12
    hist = json.loads((tmp_path / "a" / "history.json").read_text())["workloads"][0]
    assert len(hist["hypervolume"]) == 12
    assert hist["hypervolume"] == sorted(hist["hypervolume"])       # never decreases
    # Every evaluation of the space (budget 24 = the whole space) gives the exhaustive front.
    full = write_search(tmp_path, replace_once(small_search, "budget: 12", "budget: 24"),
                        "full.yaml")
    s = run_search(full, tmp_path / "full", jobs=1, progress=False)
    assert len(s.workloads[0].evaluations) == 24
    grid = run_sweep(write_sweep(tmp_path, search_grid, "grid.yaml"), tmp_path / "grid", jobs=1,
                     progress=False)
    import sqlite3
    conn = sqlite3.connect(grid.db_path)
    rows = conn.execute('SELECT frame_time_s, cost_vcp_nodes, config_hash FROM points '
                        'WHERE frame_time_s <= 0.05').fetchall()
    conn.close()
    idx = non_dominated([(t, c) for t, c, _ in rows])
    # (Designs equal in both objectives are one point of the front.)
    exhaustive = sorted((rows[i][0], rows[i][1]) for i in idx)
    got = sorted((p["objectives"]["frame_time_s"], p["objectives"]["cost.vcp_nodes"])
                 for p in _front(tmp_path / "full")["workloads"][0]["front"])
    assert got == exhaustive and len(got) >= 3
    # By hand: a tree over k leaves has k - 1 nodes, and a folded machine (k < n = 32) one
    # more, its pass accumulator: 4, 8, 16 and 31 nodes for k = 4, 8, 16, 32.  The 32^3
    # frame is set by the memory (n/nodes cycles of 25 ns per ray plane), so the front is
    # one point per tree size.
    costs = sorted(p["objectives"]["cost.vcp_nodes"]
                   for p in _front(tmp_path / "full")["workloads"][0]["front"])
    assert costs[0] == 4.0 and all(c in (4, 8, 16, 31) for c in costs)


def _designs(out):
    return [[(p["config_hash"], p["parameters"], p["objectives"]) for p in w["front"]]
            for w in _front(out)["workloads"]]


def test_points_of_a_sweep_are_not_evaluated_again_and_give_the_same_front(
        tmp_path, replace_once, search_grid, small_search, write_search, write_sweep):
    path = write_search(tmp_path, small_search)
    fresh = run_search(path, tmp_path / "fresh", jobs=1, progress=False)
    run_sweep(write_sweep(tmp_path, search_grid, "grid.yaml"), tmp_path / "one-store", jobs=1,
              progress=False)
    reused = run_search(path, tmp_path / "one-store", jobs=1, progress=False)
    assert reused.evaluated_now == 0 and reused.reused == 12 and fresh.reused == 0
    # The same designs and values (point numbers are the store's: the sweep's here).
    assert _designs(tmp_path / "one-store") == _designs(tmp_path / "fresh")
    # A second search with another seed in the same store reuses what the first evaluated.
    other = write_search(tmp_path, replace_once(small_search, "seed: 3", "seed: 4"), "o.yaml")
    again = run_search(other, tmp_path / "fresh", jobs=1, progress=False)
    assert again.reused + again.evaluated_now == 12 and again.reused > 0


def test_a_rerun_resumes_without_evaluating_anything(tmp_path, capsys, small_search, write_search):
    path = write_search(tmp_path, small_search)
    out = tmp_path / "out"
    assert main(["optimize", str(path), "--out", str(out), "--jobs", "1", "--quiet"]) == 0
    first = (out / "front.json").read_bytes()
    assert main(["optimize", str(path), "--out", str(out), "--jobs", "1", "--quiet",
                 "--json"]) == 0
    printed = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert printed == json.loads(first)
    assert (out / "front.json").read_bytes() == first


def test_the_example_search_files_are_valid(root_dir):
    files = sorted((root_dir / "sweeps").glob("search-*.yaml"))
    assert len(files) >= 2
    for f in files:
        spec = load_search(f)
        assert spec.config.budget >= 1 and spec.objectives
    small = load_search(root_dir / "tests" / "data" / "search-small.yaml")   # the docs' quick one
    assert small.config.budget == 12 and small.sweep.fidelity == "analytic"
    two = load_search(root_dir / "sweeps" / "search-two-workloads.yaml")
    assert [w.name for w in two.workloads] == ["standard", "close-oblique"]


def test_a_constraint_on_the_bottleneck_keeps_only_those_points(tmp_path, replace_once,
                                                                small_search, write_search):
    text = replace_once(small_search, '["frame_time_s <= 0.05"]', "['bottleneck != \"pvm\"']")
    text = replace_once(text, "budget: 12", "budget: 24")
    s = run_search(write_search(tmp_path, text), tmp_path / "o", jobs=1, progress=False)
    import sqlite3
    conn = sqlite3.connect(s.db_path)
    limited = dict(conn.execute("SELECT config_hash, bottleneck FROM points"))
    conn.close()
    feasible = {e.config_hash for e in s.workloads[0].evaluations if e.violation == 0}
    assert feasible == {h for h, b in limited.items() if b != "pvm"}
    assert 0 < len(feasible) < 24


def test_dse_validate_recognises_a_search_file(tmp_path, capsys, replace_once, small_search,
                                               write_search):
    assert main(["validate", str(write_search(tmp_path, small_search))]) == 0
    assert "search" in capsys.readouterr().out
    bad = write_search(tmp_path, replace_once(small_search, "cost.vcp_nodes: min",
                                              "cost.vcp_node: min"), "b.yaml")
    assert main(["validate", str(bad)]) == 2
    assert "objectives.cost.vcp_node" in capsys.readouterr().err


def test_a_space_of_no_valid_machine_is_one_clear_error(tmp_path, capsys, replace_once,
                                                        small_search, write_search):
    # vmu.nodes above volume.n = 32 is never a machine.
    text = replace_once(small_search, "{choices: [4, 8, 16, 32]}", "{choices: [64, 128]}")
    path = write_search(tmp_path, text)
    assert main(["optimize", str(path), "--out", str(tmp_path / "o"), "--quiet",
                 "--jobs", "1"]) == 2
    err = capsys.readouterr().err
    assert "is a valid machine" in err and "vmu.nodes" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()          # nothing ran: nothing left behind
