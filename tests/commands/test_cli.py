"""The command line: JSON output, summaries, and bad input with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest



def test_simulate_json_has_the_promised_fields(models_dir, run_dse):
    code, out, err = run_dse("simulate", str(models_dir / "akashi92.yaml"), "--set",
                          "rdp.culling=false", "--fidelity", "analytic", "--json")
    assert code == 0
    r = json.loads(out)
    for key in ("frame_time_s", "rays_total", "rays_dispatched", "latency_s",
                "initiation_interval_s", "bottleneck", "fidelity", "utilization", "wall_s"):
        assert key in r
    assert r["rays_dispatched"] == 262144
    assert 0.0262144 <= r["frame_time_s"] <= 0.0262164
    assert r["fidelity"] == "analytic"


def test_simulate_summary_is_readable(models_dir, scenes_dir, run_dse):
    code, out, _ = run_dse("simulate", str(models_dir / "akashi92.yaml"), "--scene",
                        str(scenes_dir / "close-oblique.yaml"), "--set", "screen.width=64",
                        "--set", "screen.height=64")
    assert code == 0
    assert "frame time:" in out and "bottleneck:" in out and "fidelity:            event" in out


def test_repeated_set_overrides_apply(models_dir, run_dse):
    code, out, _ = run_dse("simulate", str(models_dir / "akashi92.yaml"), "--set",
                        "vcp.node_latency_ns=250", "--set", "screen.width=32",
                        "--set", "screen.height=32", "--json")
    r = json.loads(out)
    assert r["bottleneck"] == "vcp" and r["initiation_interval_s"] == pytest.approx(250e-9)


@pytest.mark.parametrize("argv, needle", [
    (["simulate", "nope.yaml"], "nope.yaml: file not found"),
    (["simulate", "{model}", "--set", "vcp.latency=3"], "vcp.latency = 3: unknown key"),
    (["simulate", "{model}", "--set", "screen.width=0"], "screen.width = 0: must be >= 1"),
    (["simulate", "{model}", "--scene", "{bad_scene}"], "camera.eye"),
    (["simulate", "{model}", "--scene", "{big_scene}"], "larger than the machine's volume"),
    (["simulate", "{model}", "--set", "memory.cycle_ns"], "KEY=VALUE"),
    (["validate", "{bad_scene}"], "camera.eye"),
])
def test_bad_input_exits_2_with_one_clear_line(tmp_path, argv, needle, models_dir, run_dse):
    bad_scene = tmp_path / "bad.yaml"
    bad_scene.write_text("camera: {eye: [1, 1, 1], look_at: [1, 1, 1]}\nvolume: {dims: [4, 4, 4]}\n")
    big_scene = tmp_path / "big.yaml"
    big_scene.write_text("camera: {eye: [0, -2000, 0], look_at: [0, 0, 0]}\n"
                         "volume: {dims: [1024, 16, 16]}\n")
    argv = [a.format(model=models_dir / "akashi92.yaml", bad_scene=bad_scene, big_scene=big_scene)
            for a in argv]
    code, out, err = run_dse(*argv)
    assert code == 2
    assert needle in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_validate_accepts_the_committed_files(models_dir, scenes_dir, run_dse):
    files = [str(models_dir / "akashi92.yaml")] + [str(p) for p in
                                                     sorted(scenes_dir.glob("*.yaml"))]
    code, out, err = run_dse("validate", *files)
    assert code == 0, err
    assert out.count(": ok") == len(files)


def test_console_script_runs_as_a_module(models_dir, root_dir):
    r = subprocess.run([sys.executable, "-m", "dse", "simulate", str(models_dir / "akashi92.yaml"),
                        "--set", "screen.width=0"], capture_output=True, text=True, cwd=root_dir)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_reproduce_writes_the_headline(tmp_path, monkeypatch, run_dse):
    import dse.report.reproduce.run as rep
    monkeypatch.setattr(rep, "SIZES_N", (64, 512))
    monkeypatch.setattr(rep, "CYCLES_NS", (25, 100))
    code, out, err = run_dse("reproduce", "--out", str(tmp_path), "--quiet",
                          "--no-images")
    assert code == 0
    md = (tmp_path / "reproduce.md").read_text()
    assert "26.215255 ms" in md and "25.000000 ms" in md and "250,000" in md
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["full_screen"]["event"]["rays_dispatched"] == 262144
    assert data["full_screen"]["rel_diff"] < 1e-9
    # the answer is printed at the end: the paper's 25 ms beside the model and why
    tail = out.strip().splitlines()[-5:]
    assert tail[0].startswith("paper:") and "25.000000 ms" in tail[0]
    assert "26.215255 ms" in tail[1] and "262,144 x 100 ns = 26.214400 ms" in tail[2]
    assert "4.86 %" in tail[2] and "with culling" in tail[3]
    assert tail[4].startswith("report:") and str(tmp_path / "index.html") in tail[4]
    # --json: one object with the same headline (the files are already written)
    paths = sorted(tmp_path.rglob("*"))
    monkeypatch.setattr(rep, "run_reproduce", lambda **kw: paths)
    code, out, err = run_dse("reproduce", "--out", str(tmp_path), "--json")
    j = json.loads(out)
    assert code == 0 and j["headline"]["full_screen_frame_s"] == pytest.approx(0.026215255)
    assert j["headline"]["paper_frame_s"] == 0.025 and j["report"].endswith("index.html")
