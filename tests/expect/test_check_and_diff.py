"""``dse check`` (expectations files) and ``dse diff`` (two models) on hand-worked cases.

Hand-worked: the paper's machine with culling off on an 8 x 8 screen dispatches 64
rays; the PVM (100 ns) limits, so the frame is 63 x 100 ns plus one ray's latency
through the empty pipeline, 50 + 100 + 35 + 9 x 80 + 50 = 955 ns: 7,255 ns.  On a
10 ns memory (models/tech-sram10.yaml) the VCP's 80 ns limits and the latency is
865 ns: 63 x 80 + 865 = 5,905 ns.
"""

from __future__ import annotations

import json

import pytest
import yaml


FRAME_S, FRAME_SRAM_S = 7255e-9, 5905e-9


@pytest.fixture
def expectations(models_dir):
    """``expectations(folder, expect, tolerances=None, name="expect.yaml",
    model="akashi92.yaml")``: write an expectations file of one case (the hand-worked 8 x 8
    screen with culling off) pinning ``expect``; its path."""
    def write(folder, expect, tolerances=None, name="expect.yaml", model="akashi92.yaml"):
        data = {"model": str(models_dir / model), "fidelity": "analytic",
                "tolerances": tolerances or {"frame_time_s": {"rel": 1e-9}},
                "cases": {"small-full-screen": {
                    "set": {"rdp.culling": False, "screen.width": 8, "screen.height": 8},
                    "expect": expect}}}
        path = folder / name
        path.write_text("# pinned figures\n" + yaml.safe_dump(data, sort_keys=False))
        return path
    return write


def test_what_holds_passes(tmp_path, expectations, run_dse):
    path = expectations(tmp_path, {"frame_time_s": FRAME_S, "bottleneck": "pvm",
                            "latency_s": 955e-9, "rays_dispatched": 64},
                 {"frame_time_s": {"rel": 1e-9}, "latency_s": {"abs": 1e-15}})
    code, out, err = run_dse("check", path)
    assert code == 0 and "all 4 pinned fields within tolerance" in out and err == ""


def test_a_moved_field_exits_1_with_how_much_and_the_unit(tmp_path, expectations, run_dse):
    path = expectations(tmp_path, {"frame_time_s": 7.2e-6, "bottleneck": "vcp"})
    code, out, err = run_dse("check", path)
    assert code == 1 and "2 pinned field(s) moved" in err
    rows = {line.split()[1]: line.split() for line in out.splitlines()[2:4]}
    # frame: 7.255 us against 7.2 us: +55 ns, +0.764 %, in seconds
    assert rows["frame_time_s"][2:] == ["7.2e-06", "7.255e-06", "+5.5e-08", "+0.764%",
                                        "±7.2e-15", "s"]
    assert rows["bottleneck"][2:] == ["vcp", "pvm", "differs", "equal"]
    code, out, err = run_dse("check", path, "--json")
    j = json.loads(out)
    assert code == 1 and j["moved"] == 2 and j["rows"][0]["diff"] == pytest.approx(55e-9)


def test_an_absolute_or_relative_tolerance_lets_a_small_change_pass(tmp_path, expectations,
                                                                   run_dse):
    for tol in ({"abs": 1e-8}, {"rel": 1e-3}):
        path = expectations(tmp_path, {"frame_time_s": 7.25e-6}, {"frame_time_s": tol})
        assert run_dse("check", path)[0] == 0, tol          # 5 ns off
    path = expectations(tmp_path, {"frame_time_s": 7.25e-6}, {"frame_time_s": {"abs": 1e-9}})
    assert run_dse("check", path)[0] == 1


def test_update_rewrites_the_expected_values_atomically_and_keeps_the_rest(tmp_path, expectations,
                                                                           run_dse):
    path = expectations(tmp_path, {"frame_time_s": 1.0, "bottleneck": "vcp"})
    code, out, err = run_dse("check", path, "--update")
    assert code == 0 and "expected values rewritten" in out
    data = yaml.safe_load(path.read_text())
    case = data["cases"]["small-full-screen"]
    assert case["expect"] == {"frame_time_s": pytest.approx(FRAME_S, rel=1e-12),
                              "bottleneck": "pvm"}
    assert case["set"]["screen.width"] == 8 and data["tolerances"]["frame_time_s"] == {
        "rel": 1e-9}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["expect.yaml"]   # no temp file
    assert run_dse("check", path)[0] == 0


def test_json_files_stay_json_on_update(tmp_path, models_dir, run_dse):
    path = tmp_path / "e.json"
    path.write_text(json.dumps({"model": str(models_dir / "akashi92.yaml"), "fidelity": "analytic",
                                "tolerances": {"frame_time_s": {"rel": 1e-09}},
                                "cases": {"c": {"set": {"rdp.culling": False,
                                                        "screen.width": 8, "screen.height": 8},
                                                "expect": {"frame_time_s": 0.0}}}}))
    assert run_dse("check", path)[0] == 1
    assert run_dse("check", path, "--update")[0] == 0
    assert json.loads(path.read_text())["cases"]["c"]["expect"]["frame_time_s"] == \
        pytest.approx(FRAME_S)


@pytest.mark.parametrize("edit, needle", [
    (lambda d: d.update(colour="red"), "colour = 'red': unknown key"),
    (lambda d: d["cases"]["small-full-screen"]["expect"].update(frame_s=1),
     "cases.small-full-screen.expect.frame_s = 'frame_s': is not a field of the result"),
    (lambda d: d["tolerances"].update(latency_s={"pct": 1}), "tolerances.latency_s"),
    (lambda d: d["tolerances"].update(latency_s={"rel": -1}), "must be a number >= 0"),
    (lambda d: d.update(fidelity="fast"), "fidelity = 'fast': must be one of"),
    (lambda d: d["cases"]["small-full-screen"].update(scene="nope.yaml"), "nope.yaml"),
    (lambda d: d.update(cases={}), "cases: must list at least one case"),
])
def test_bad_expectations_exit_2_with_one_line(tmp_path, edit, needle, expectations, run_dse):
    path = expectations(tmp_path, {"frame_time_s": FRAME_S})
    data = yaml.safe_load(path.read_text())
    edit(data)
    path.write_text(yaml.safe_dump(data))
    code, out, err = run_dse("check", path)
    assert code == 2 and needle in err, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_diff_shows_two_models_with_the_change_and_its_unit(models_dir, run_dse):
    code, out, err = run_dse("diff", models_dir / "akashi92.yaml",
                          models_dir / "tech-sram10.yaml",
                          "--set", "rdp.culling=false", "--set", "screen.width=8",
                          "--set", "screen.height=8", "--json")
    rows = {r["field"]: r for r in json.loads(out)["rows"]}
    assert code == 0
    assert rows["frame_time_s"]["expected"] == pytest.approx(FRAME_S, abs=1e-15)
    assert rows["frame_time_s"]["actual"] == pytest.approx(FRAME_SRAM_S, abs=1e-15)
    assert rows["frame_time_s"]["diff"] == pytest.approx(-1350e-9) and \
        rows["frame_time_s"]["unit"] == "s"
    assert (rows["bottleneck"]["expected"], rows["bottleneck"]["actual"]) == ("pvm", "vcp")
    assert rows["rays_dispatched"]["ok"] is True
    code, out, err = run_dse("diff", models_dir / "akashi92.yaml",
                          models_dir / "tech-sram10.yaml", "--set", "screen.width=8",
                          "--set", "screen.height=8", "--field", "latency_s")
    assert "latency_s" in out and "-9e-08" in out and "1 of 1 fields differ" in out


def test_validate_knows_an_expectations_file(tmp_path, expectations, golden_dir, run_dse):
    code, out, err = run_dse("validate", golden_dir / "timing.json")
    assert code == 0 and out.strip().endswith("ok (expectations)")
    path = expectations(tmp_path, {"frame_time_s": FRAME_S})
    data = yaml.safe_load(path.read_text())
    data["cases"]["small-full-screen"]["set"]["vcp.latency"] = 3
    path.write_text(yaml.safe_dump(data))
    code, out, err = run_dse("validate", path)
    assert code == 2 and f"{path}: cases.small-full-screen:" in err
    assert "vcp.latency = 3: unknown key" in err
