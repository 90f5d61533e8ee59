"""``dse bench``: the tier benchmark runs a sweep file's points and writes its report."""

from __future__ import annotations

import json

import pytest

from dse.bench import tiers as bench_tiers
from dse.bench.report import REPORT_FILES, bench_markdown
from dse.cli import main

SWEEP = """\
schema_version: 1
name: tiny-bench
model: {model}
scenes: [standard]
design: zip
fidelity: event
axes:
  screen.width: [24, 32]
  screen.height: [24, 32]
  rdp.cull_mode: [pixels, pixels]
  rdp.pixel_test_ns: [0.0, 30.0]
  run.frames: [1, 2]
"""


@pytest.fixture
def fast_side_benches(monkeypatch):
    """Keep the kernel and renderer comparisons out of these (their own modules test them)."""
    monkeypatch.setattr(bench_tiers, "kernel_figures", lambda quick: {"machine": {"skipped": "t"}})
    monkeypatch.setattr(bench_tiers, "renderer_figures", lambda quick: None)


def test_bench_runs_every_tier_on_every_point_and_writes_the_report(tmp_path, models_dir,
                                                                     fast_side_benches):
    sweep = tmp_path / "bench.yaml"
    sweep.write_text(SWEEP.format(model=models_dir / "akashi92.yaml"))
    out = tmp_path / "report"
    assert main(["bench", "--sweep", str(sweep), "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(REPORT_FILES)
    r = json.loads((out / "summary.json").read_text())
    assert [p["index"] for p in r["points"]] == [0, 1]
    assert r["points"][1]["label"] == "screen.width=32, screen.height=32, " \
                                      "rdp.cull_mode=pixels, rdp.pixel_test_ns=30, run.frames=2"
    for p in r["points"]:
        assert p["vector"]["rel_error"] == 0.0 and p["auto"]["rel_error"] == 0.0
        assert p["sampled"]["coverage"] == 1.0
    assert r["points"][0]["auto"]["chose"] == "analytic"
    assert r["points"][1]["auto"]["chose"] == "vector"
    assert r["tiers"]["analytic"]["points_per_s_median"] > 0
    assert r["checks"]["vector_rel_error"]["met"] is True
    assert (out / "runtime_vs_error.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (out / "summary.md").read_text()
    assert "| vector |" in md and "No renderer benchmark" in md


def test_committed_bench_sweeps_expand_to_their_points(sweeps_dir):
    assert len(bench_tiers.load_points(sweeps_dir / "bench/tiers.yaml")) == 14
    quick = bench_tiers.load_points(sweeps_dir / "bench/quick.yaml")
    assert len(quick) == 6 and quick[0].label == "base model"


def test_missing_sweep_file_is_an_input_error(tmp_path, capsys):
    assert main(["bench", "--sweep", str(tmp_path / "none.yaml"), "--out",
                 str(tmp_path / "o")]) == 2
    assert "sweep file not found" in capsys.readouterr().err


def test_renderer_figures_keep_each_renderers_rate_or_say_why_the_run_failed(monkeypatch):
    import dse.bench.render as render

    def broken(**kw):
        raise RuntimeError("no VTK")
    monkeypatch.setattr(render, "run_benchmark", broken)
    assert bench_tiers.renderer_figures(True) == {"failed": "RuntimeError: no VTK"}
    monkeypatch.setattr(render, "run_benchmark", lambda **kw: {
        "size": 8, "screen": 8, "repeat": 1,
        "rows": {"emulator discrete": {"frame_s": 0.5, "samples_per_s": 2e6, "samples": 1}}})
    got = bench_tiers.renderer_figures(True)
    assert got["rows"]["emulator discrete"]["samples_per_s"] == 2e6


def test_markdown_states_missed_targets():
    r = {"quick": True, "sweep": "s.yaml", "python": "py", "machine": "m", "total_s": 1.0,
         "points": [], "kernel": {}, "renderer": None,
         "tiers": {t: {"wall_s_median": 1e-3, "wall_s_worst": 1e-3, "rel_error_median": 0.0,
                       "rel_error_worst": 0.0} for t in ("analytic", "vector", "sampled",
                                                         "auto", "event")},
         "checks": {"sampled_speedup": {"value": 12.0, "target": 20.0, "op": ">=",
                                        "met": False}}}
    r["tiers"]["analytic"]["points_per_s_median"] = 5.0
    r["tiers"]["sampled"].update(runs=1, coverage=1.0, half_width_median=0.001,
                                 half_width_worst=0.001)
    assert "| 12.0x | **missed** |" in bench_markdown(r)
