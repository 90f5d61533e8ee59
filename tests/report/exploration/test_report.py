"""``dse report DIR``: reports of real sweeps and of stores of every shape."""

from __future__ import annotations

import json
import re

import pytest

from dse.cli import main
from dse.sweep.run import run_sweep

#: Small screens keep the sweeps and the traced timeline fast ({close}: a scene file).
TINY = """
name: tiny
scenes: [standard, {close}]
axes:
  volume.n: [128, 256]
  memory.cycle_ns: [25, 100, 190]
derived:
  vmu.nodes: volume.n
  screen.width: 64
  screen.height: 48
  rdp.ray_setup_ns: memory.cycle_ns / 2
constraints:
  - max(scene.nx, scene.ny, scene.nz) <= volume.n
fidelity: analytic
"""


@pytest.fixture
def stored_tiny_sweep(tmp_path, write_sweep, scenes_dir):
    """The TINY sweep run into ``tmp_path/sweep`` (9 points stored)."""
    path = write_sweep(tmp_path, TINY.format(close=scenes_dir / "close-oblique.yaml"))
    summary = run_sweep(path, tmp_path / "sweep", jobs=1, progress=False)
    assert summary.stored_done == 9
    return tmp_path / "sweep"


def _report(capsys, *argv) -> tuple[int, str, str]:
    code = main(["report", *argv, "--quiet"])
    out = capsys.readouterr()
    return code, out.out, out.err


def _report_md(capsys, store, out, *argv) -> str:
    """``dse report STORE --out OUT ARGV``, which must succeed; the Markdown it wrote."""
    code, _, err = _report(capsys, str(store), "--out", str(out), *argv)
    assert code == 0, err
    return (out / "report.md").read_text()


def _files(folder) -> dict:
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_report_of_a_real_sweep_has_every_section_and_is_byte_identical(tmp_path, capsys,
                                                                         stored_tiny_sweep):
    code, out, err = _report(capsys, str(stored_tiny_sweep), "--out", str(tmp_path / "a"))
    assert code == 0, err
    assert str(tmp_path / "a" / "index.html") in out
    code, _, _ = _report(capsys, str(stored_tiny_sweep), "--out", str(tmp_path / "b"))
    first, second = _files(tmp_path / "a"), _files(tmp_path / "b")
    assert first == second                       # regenerating gives the same bytes
    md = first["report.md"].decode()
    for heading in ("## The question", "## Frame time", "## What limits each point",
                    "### Pipeline timeline", "## Cost against speed", "## Sensitivity",
                    "## Every point"):
        assert heading in md
    # axes recognised from the data; derived keys are not axes
    assert "| `volume.n` | n (voxels per edge) | 2 | 128, 256 | `vmu.nodes` |" in md
    assert "| `memory.cycle_ns` | memory cycle (ns) | 3 | 25, 100, 190 | `rdp.ray_setup_ns` |" \
        in md
    assert "| `scene` | scene | 2 | standard, close-oblique | — |" in md
    assert "\n| `rdp.ray_setup_ns` |" not in md and "\n| `vmu.nodes` |" not in md
    assert "`screen.width` = 64" in md
    # every figure the Markdown links is written, and the HTML embeds each one
    links = re.findall(r"\]\(figures/([^)]+)\)", md)
    assert len(links) >= 6 and all(f"figures/{n}" in first for n in links)
    page = first["index.html"].decode()
    assert page.count('src="data:image/png;base64,') == len(links)
    assert "http://" not in page.replace("http://www.w3.org", "") and "https://" not in page
    # The only scripts: the interactive front's data and its inline code (nothing loaded).
    scripts = re.findall(r"<script[^>]*>", page)
    assert scripts == ['<script type="application/json" class="iv-data">', "<script>"]
    assert len(page.encode()) < 2 * 2 ** 20
    # Workloads apart: the standard view follows volume.n, so three workloads, each with
    # its own sections; nothing is compared across them.
    assert "## Workloads" in md and "`volume.n` changes the workload" in md
    for w in ("standard view, n = 128 (128³ volume)", "standard view, n = 256 (256³ volume)",
              "close-oblique"):
        assert f"## Workload: {w}" in md and f"### Frame time — {w}" in md
        assert f"### Cost against speed — {w}" in md
    assert md.count("### Pipeline timeline") == 1


def test_the_timeline_traces_the_chosen_point(tmp_path, capsys, stored_tiny_sweep):
    md = _report_md(capsys, stored_tiny_sweep, tmp_path / "r", "--point", "2")
    # Inside its workload's section (the standard view at n = 128), which names n.
    timeline = md.split("### Pipeline timeline — standard view, n = 128 (128³ volume)")[1]
    assert "re-run on point 2 (memory.cycle_ns = 190, scene standard)" in timeline
    # at 190 ns the PVM limits: every unit takes a new ray every 190 ns in the steady state
    assert "| PVM | 190 | 190 | 190 |" in md
    md = _report_md(capsys, stored_tiny_sweep, tmp_path / "n", "--no-timeline")
    assert "No timeline: left out (--no-timeline)." in md


def test_one_sampled_axis_shows_its_intervals(tmp_path, capsys, make_store):
    rows = []
    for k, c in enumerate((50.0, 100.0, 150.0)):
        t = 0.01 + 0.001 * k
        rows.append({"config": {"memory.cycle_ns": c}, "frame_time_s": t,
                     "ci_low_s": t * 0.99, "ci_high_s": t * 1.01, "tier": "sampled",
                     "bottleneck": "pvm", "utilization_pvm": 0.9})
    store = make_store(tmp_path / "s", rows, ["memory.cycle_ns"], fidelity="sampled")
    md = _report_md(capsys, store, tmp_path / "r", "--no-timeline")
    assert "3 points are sampled estimates with a 99 % confidence interval" in md
    assert "| 99 % interval (ms) |" in md
    assert "| 100 | 11 | 11 | 11 | PVM | 10.89 … 11.11 |" in md


def test_failed_points_and_categorical_axes(tmp_path, capsys, make_store):
    rows = []
    for interp in ("discrete", "continuous"):
        for culling in (True, False):
            ok = not (interp == "continuous" and not culling)
            rows.append({"config": {"vmu.interpolation": interp, "rdp.culling": culling},
                         "status": "done" if ok else "failed",
                         "frame_time_s": (0.015 if culling else 0.026) * (4 if interp ==
                                                                          "continuous" else 1)
                         if ok else None,
                         "error": None if ok else "RuntimeError: boom (at x.py:1)",
                         "bottleneck": "pvm" if ok else None})
    store = make_store(tmp_path / "s", rows, ["vmu.interpolation", "rdp.culling"])
    md = _report_md(capsys, store, tmp_path / "r")
    assert "4 stored (3 done, 1 failed)" in md
    assert "## Failed points" in md and "RuntimeError: boom" in md
    assert "vmu.interpolation = continuous, rdp.culling = false" in md
    assert "| continuous, discrete |" in md and "| false, true |" in md
    assert "failed" in md.split("## Frame time")[1].split("## What limits")[0]
    # Booleans as written (the store holds 1/0), everywhere: the per-point table too.
    every = md.split("## Every point")[1]
    assert "| discrete | true |" in every and "| continuous | false |" in every
    assert "| 1 |" not in every.replace("| 1 | standard", "")
    # The two categorical axes are summarised level by level, never as one median.
    ft = md.split("## Frame time")[1].split("## What limits")[0]
    assert "| vmu.interpolation = discrete, rdp.culling = true | 1 | 15 | 15 | 15 | PVM |" in ft
    assert "| vmu.interpolation = continuous, rdp.culling = true | 1 | 60 | 60 | 60 | PVM |" in ft


def test_heat_maps_split_a_boolean_axis_and_label_cells_readably(tmp_path, capsys,
                                                                make_store, monkeypatch):
    import dse.report.exploration.frame_time as frame_time
    from dse.report.data.results import load_results
    from dse.report.document import Document
    from dse.report.exploration.shared import ReportInputs
    from dse.report.figures import _maps as maps
    rows = []
    for culling in (True, False):
        for c in (50.0, 100.0, 150.0):
            for lat in (40.0, 80.0):
                rows.append({"config": {"rdp.culling": culling, "memory.cycle_ns": c,
                                        "vcp.node_latency_ns": lat},
                             "frame_time_s": c * 1e-4 * (1 if culling else 2) + lat * 1e-6,
                             "bottleneck": "pvm"})
    store = make_store(tmp_path / "s", rows, ["rdp.culling", "memory.cycle_ns",
                                              "vcp.node_latency_ns"])
    md = _report_md(capsys, store, tmp_path / "r", "--no-timeline")
    # One map per level of rdp.culling (panels of one figure), over the two numeric axes.
    assert "one map per combination of the categorical axes' levels (rdp.culling" in md
    assert (tmp_path / "r" / "figures" / "frame-time-maps.png").exists()
    res = load_results(store)
    doc = Document("t")
    seen = []
    orig = maps.heatmap_figure

    def spy(results, pairs, *a, **k):
        seen.append([(p[0].key, p[1].key, p[3], len(p[2].rows)) for p in pairs])
        return orig(results, pairs, *a, **k)
    monkeypatch.setattr(frame_time, "heatmap_figure", spy)
    frame_time.maps_section(doc, res, res.axes, "frame_time_s", "m", "Frame time (ms)", 6,
                            ReportInputs())
    assert sorted(seen[0]) == [("memory.cycle_ns", "vcp.node_latency_ns",
                                "rdp.culling = false", 6),
                               ("memory.cycle_ns", "vcp.node_latency_ns",
                                "rdp.culling = true", 6)]
    assert maps.CELL_FONT_PT >= 9 and maps.SMALL_CELL_FONT_PT >= 8


def test_a_single_point_sweep_still_reports(tmp_path, capsys, make_store):
    store = make_store(tmp_path / "s", [{"config": {}, "frame_time_s": 0.015,
                                         "bottleneck": "pvm"}], [])
    md = _report_md(capsys, store, tmp_path / "r", "--no-timeline")
    assert "No value varies between the points" in md
    assert "Fewer than two finished points or no axis" in md


def test_many_axes_of_a_sampled_design(tmp_path, capsys, write_sweep):
    import yaml
    spec = {"name": "lhs", "design": "lhs", "samples": 24, "seed": 3, "fidelity": "analytic",
            "axes": {"memory.cycle_ns": {"from": 25, "to": 190},
                     "lut.latency_ns": {"from": 10, "to": 100},
                     "vcp.node_latency_ns": {"from": 20, "to": 320, "scale": "log"},
                     "rdp.ray_setup_ns": {"from": 10, "to": 200},
                     "vmu.interpolation": ["discrete", "continuous"]},
            "derived": {"screen.width": 32, "screen.height": 32}}
    run_sweep(write_sweep(tmp_path, yaml.safe_dump(spec)), tmp_path / "s", jobs=1,
              progress=False)
    md = _report_md(capsys, tmp_path / "s", tmp_path / "r")
    sens = md.split("## Sensitivity")[1].split("##")[0]
    for label in ("memory cycle (ns)", "LUT latency (ns)", "VCP node latency (ns)",
                  "RDP ray setup (ns)", "interpolation"):
        assert f"| {label} |" in sens
    assert "regression" in sens          # no pairs in a Latin hypercube
    assert "(continuous)" in md          # 24 distinct values of a range axis


def test_image_benchmark_and_calibration_results_are_shown(tmp_path, capsys, make_store):
    rows = [{"config": {"lut.delta_d_levels": lev}, "frame_time_s": 0.015, "bottleneck": "pvm",
             "psnr_db": 30.0 + 5 * k, "rms": 0.03 / (k + 1), "outputs": "timing,image_error"}
            for k, lev in enumerate((1, 4, 16))]
    store = make_store(tmp_path / "s", rows, ["lut.delta_d_levels"])
    # The format dse bench writes (reports/bench/summary.json): tiers under each point.
    (tmp_path / "bench.json").write_text(json.dumps({"points": [
        {"label": "p", "analytic": {"wall_s": 1e-5, "rel_error": 0.0},
         "sampled": {"wall_s": 0.1, "rel_error": 2e-4}, "event": {"wall_s": 2.0}}]}))
    cal = tmp_path / "cal"
    cal.mkdir()
    (cal / "predictive.json").write_text(json.dumps({"observations": [], "predict": {
        "quantity": "frame_time_s", "unit": "s", "points": [
            {"label": "n=128", "median": 0.0148, "q025": 0.0140, "q16": 0.0145, "q84": 0.0151,
             "q975": 0.0156, "published": 0.0150}]}}))
    md = _report_md(capsys, store, tmp_path / "r", "--no-timeline", "--bench",
                    str(tmp_path / "bench.json"), "--calibration", str(cal))
    assert "## Image quality" in md and "| `psnr_db` | 30 | 35 | 40 | 3 |" in md
    assert "## Benchmark: run time against error" in md
    assert "| sampled | 1 | 0.1 | 2.00e-04 |" in md and "| event | 1 | 2 | 0 (exact) |" in md
    assert "## Calibration: posterior-predictive bands" in md
    assert "| n=128 | 0.0148 | 0.0145 … 0.0151 | 0.014 … 0.0156 | 0.015 |" in md
    assert (tmp_path / "r" / "figures" / "image-psnr-db.png").exists()


@pytest.mark.parametrize("argv, needle", [
    (["{missing}"], "has no sweep results (no results.sqlite)"),
    (["{sweep}", "--point", "99"], "--point = 99: is not a point of this sweep"),
    (["{sweep}", "--bench", "{missing}"], "--bench = "),
    (["{sweep}", "--calibration", "{sweep}"], "has no predictive.json"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, make_store, argv, needle):
    make_store(tmp_path / "s", [{"config": {}, "frame_time_s": 0.015, "bottleneck": "pvm"}], [])
    argv = [a.format(missing=tmp_path / "nope", sweep=tmp_path / "s") for a in argv]
    code, out, err = _report(capsys, *argv, "--out", str(tmp_path / "r"))
    assert code == 2
    assert needle in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r" / "index.html").exists()


def test_a_sweep_report_carries_the_same_numbers_in_both(tmp_path, write_sweep, scenes_dir,
                                                          numbers_of_markdown, numbers_of_html):
    import yaml

    from dse.report.exploration.build import report_sweep
    spec = {"name": "small", "scenes": ["standard", str(scenes_dir / "close-oblique.yaml")],
            "axes": {"volume.n": {"from": 64, "to": 512, "steps": 4, "scale": "log"},
                     "memory.cycle_ns": {"from": 25, "to": 190, "steps": 5},
                     "rdp.culling": [True, False]},
            "derived": {"vmu.nodes": "volume.n", "screen.width": 32, "screen.height": 32},
            "constraints": ["max(scene.nx, scene.ny, scene.nz) <= volume.n"],
            "fidelity": "analytic"}
    run_sweep(write_sweep(tmp_path, yaml.safe_dump(spec)), tmp_path / "s", jobs=1,
              progress=False)
    report_sweep(tmp_path / "s", tmp_path / "r", timeline=True)
    md = numbers_of_markdown((tmp_path / "r" / "report.md").read_text())
    page = numbers_of_html((tmp_path / "r" / "index.html").read_text())
    assert len(md) > 300 and md == page
