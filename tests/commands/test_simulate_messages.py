"""What a user is told: the latency named for what it is, a cheaper exact tier when a run is long."""

from __future__ import annotations

import json

import dse.commands.simulate as sim_cmd


SMALL = ["--set", "screen.width=32", "--set", "screen.height=32"]


def test_the_latency_line_says_it_is_through_the_empty_pipeline(models_dir, run_dse):
    code, out, err = run_dse("simulate", str(models_dir / "akashi92.yaml"), *SMALL)
    line = next(l for l in out.splitlines() if l.startswith("latency per ray:"))
    # 50 (RDP) + 100 (memory) + 35 (LUT) + 9 x 80 (VCP levels) + 50 (SP) = 955 ns
    assert "955 ns through the empty pipeline" in line and "mean under load" in line


def test_the_json_names_the_empty_pipeline_latency_apart_from_the_mean(models_dir, run_dse):
    code, out, _ = run_dse("simulate", str(models_dir / "akashi92.yaml"), *SMALL, "--json")
    j = json.loads(out)
    assert j["empty_pipeline_latency_s"] == j["latency_s"] == 955e-9
    # under load a ray waits in the FIFOs behind the PVM: its mean latency is longer
    assert j["ray_latency_mean_s"] > j["empty_pipeline_latency_s"]


def test_a_long_event_run_says_that_a_cheaper_tier_is_exact(monkeypatch, models_dir, run_dse):
    monkeypatch.setattr(sim_cmd, "LONG_EVENT_RUN_S", 0.0)
    code, out, err = run_dse("simulate", str(models_dir / "akashi92.yaml"), *SMALL, "--json")
    assert code == 0 and json.loads(out)["fidelity"] == "event"
    assert "vector tier is exact" in err and "--fidelity auto" in err
    code, out, err = run_dse("simulate", str(models_dir / "akashi92.yaml"), *SMALL,
                          "--fidelity", "auto")
    assert "note:" not in err


def test_a_short_event_run_has_no_note(models_dir, run_dse):
    code, out, err = run_dse("simulate", str(models_dir / "akashi92.yaml"), *SMALL)
    assert code == 0 and err == ""
