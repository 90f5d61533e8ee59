"""``--json`` on every command that produces a result: one JSON object on stdout."""

from __future__ import annotations

import json

import pytest

from dse.cli import main


def _json(capsys, *argv):
    code = main(list(argv))
    cap = capsys.readouterr()
    lines = cap.out.strip().splitlines()
    assert len(lines) == 1, cap.out              # exactly one object, on one line
    return code, json.loads(lines[0]), cap.err


def test_every_result_command_has_json():
    from dse.cli import build_parser
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name in ("simulate", "validate", "reproduce", "sweep", "export", "calibrate",
                 "render", "bench", "report", "need", "stress"):
        opts = {o for a in sub.choices[name]._actions for o in a.option_strings}
        assert "--json" in opts, name


def test_validate_json_lists_every_file_and_exits_2_on_a_bad_one(tmp_path, capsys, models_dir,
                                                                 scenes_dir):
    bad = tmp_path / "bad.yaml"
    bad.write_text("camera: {eye: [1, 1, 1], look_at: [1, 1, 1]}\nvolume: {dims: [4, 4, 4]}\n")
    good = str(models_dir / "akashi92.yaml")
    code, j, err = _json(capsys, "validate", good, str(scenes_dir / "sphere.yaml"), "--json")
    assert code == 0 and j["ok"] is True
    assert [f["kind"] for f in j["files"]] == ["machine", "scene"]
    code, j, err = _json(capsys, "validate", good, str(bad), "--json")
    assert code == 2 and j["ok"] is False and j["files"][1]["ok"] is False
    assert "camera.eye" in j["files"][1]["error"] and "camera.eye" in err


def test_sweep_and_export_json(tmp_path, capsys, write_sweep, tiny_sweep):
    sweep = write_sweep(tmp_path, tiny_sweep)
    out = tmp_path / "o"
    code, j, _ = _json(capsys, "sweep", str(sweep), "--out", str(out), "--jobs", "1",
                       "--json")
    assert code == 0 and j["complete"] is True
    assert j["stored_done"] == j["planned"] > 0 and j["db_path"].endswith("results.sqlite")
    code, j2, _ = _json(capsys, "export", str(out), "--csv", str(tmp_path / "t.csv"), "--json")
    rows = (tmp_path / "t.csv").read_text().strip().splitlines()
    assert code == 0 and j2["files"] == [{"file": str(tmp_path / "t.csv"), "format": "csv",
                                          "rows": len(rows) - 1}]
    assert j2["files"][0]["rows"] == j["planned"]


def test_bench_strict_exits_1_when_a_target_is_missed(tmp_path, capsys, monkeypatch):
    import dse.bench.report as report
    import dse.bench.tiers as tiers
    checks = {"vector exact": {"met": True}, "sampled within 1 %": {"met": False}}
    monkeypatch.setattr(tiers, "run_bench", lambda sweep, quick, progress: {"checks": checks})
    monkeypatch.setattr(report, "write_report", lambda out, r: [out / "summary.md"])
    argv = ["bench", "--quick", "--out", str(tmp_path), "--quiet"]
    assert main(argv) == 0                                      # reported, not failed
    capsys.readouterr()
    assert main(argv + ["--strict"]) == 1
    assert "targets missed: sampled within 1 %" in capsys.readouterr().err
    code, j, _ = _json(capsys, *argv, "--strict", "--json")
    assert code == 1 and j["targets_missed"] == ["sampled within 1 %"]
    checks["sampled within 1 %"]["met"] = True
    capsys.readouterr()
    assert main(argv + ["--strict"]) == 0


@pytest.mark.parametrize("only", ["bad_input"])
def test_stress_json_keeps_progress_off_stdout(tmp_path, capsys, only):
    code, j, err = _json(capsys, "stress", "--only", only, "--no-load", "--out",
                         str(tmp_path / "s"), "--json")
    assert code == (1 if j["broken"] else 0)
    assert j["cases"] == sum(c["tried"] for c in j["result"]["categories"]) > 0
    assert (tmp_path / "s" / "stress.json").is_file()
