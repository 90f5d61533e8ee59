"""``dse rtl``: its files and JSON, and the inputs it refuses (exit status 2)."""

from __future__ import annotations

import json
import sys

import pytest

from dse.cli import main
from dse.io.images import read_image

from conftest import MODELS, SCENES


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_rtl_writes_verilog_frame_and_json(tmp_path, capsys):
    out = tmp_path / "twin"
    code, stdout, err = _run(capsys, "rtl", MODELS / "akashi92.yaml", "--scene",
                             SCENES / "rtl-parallel.yaml", "--set", "volume.n=4",
                             "--set", "screen.width=6", "--set", "screen.height=5",
                             "--out", out, "--json")
    assert code == 0, err
    r = json.loads(stdout)
    assert r == json.loads((out / "rtl.json").read_text())
    assert r["cycles"] == r["model_cycles"] and r["cycles_match"]
    assert r["image_max_abs_diff"] == 0.0 and r["rays_dispatched"] > 0
    assert r["defaults_applied"] == {"rdp.setup_bits": 16, "lut.output_bits": 8,
                                     "vcp.datapath_bits": 8, "lut.delta_d_levels": 4}
    assert r["unit_cycles"]["rdp"]["pixel_test"] == 9 and r["unit_cycles"]["vcp"]["latency"] == 2
    text = (out / "machine.v").read_text()
    assert "module machine(" in text and "machine.vcp" in text
    # akashi92.yaml culls by spans: the twin's RDP has its span table (5 rows: valid,
    # x_first, x_last in 3 bits each) and set-up.
    assert r["unit_cycles"]["rdp"]["span_setup"] == 2 and "reg [6:0] spans [4:0];" in text
    # The source locations are the project's own paths, not this checkout's.
    from pathlib import Path
    import dse
    root = str(Path(dse.__file__).resolve().parents[1])
    assert '(* src = "dse/rtl/' in text and root not in text
    from dse.rtl.run import verilog_sha256
    assert r["verilog_sha256"] == verilog_sha256(text)
    # The hash ignores where the source lines are: a moved line keeps the design's hash.
    moved = text.replace('(* src = "dse/rtl/pvm.py:', '(* src = "dse/rtl/pvm.py:9')
    assert moved != text and verilog_sha256(moved) == r["verilog_sha256"]
    img = read_image(out / "frame.exr")
    assert img.shape == (5, 6, 3) and img.max() > 0
    assert read_image(out / "frame.png").shape == (5, 6, 3)


@pytest.mark.parametrize("over, key", [
    (["volume.n=64"], "volume.n"),
    (["screen.width=65"], "screen.width"),
    (["vmu.interpolation=bilinear_literal"], "vmu.interpolation"),
    (["memory.kind=page_dram", "memory.row_voxels=8"], "memory.kind"),
    (["rdp.order=tiles"], "rdp.order"),
    (["vcp.datapath_bits=16"], "vcp.datapath_bits"),
])
def test_rtl_refuses_what_it_does_not_build(tmp_path, capsys, over, key):
    base = ["volume.n=8", "screen.width=8", "screen.height=8"]
    sets = [a for o in base + over for a in ("--set", o)]
    code, stdout, err = _run(capsys, "rtl", MODELS / "akashi92.yaml", "--scene",
                             SCENES / "rtl-parallel.yaml", *sets, "--out", tmp_path / "x")
    assert code == 2 and key in err and "Traceback" not in err
    assert not (tmp_path / "x" / "rtl.json").exists()


def test_rtl_without_amaranth_names_the_install_command(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "amaranth", None)
    code, stdout, err = _run(capsys, "rtl", MODELS / "akashi92.yaml", "--set", "volume.n=8",
                             "--set", "screen.width=8", "--set", "screen.height=8",
                             "--out", tmp_path / "x")
    assert code == 2 and "pip install -e '.[rtl]'" in err


def test_resource_fit_recovers_exact_laws_and_extrapolates_the_memory():
    from dse.rtl.fit import fit_resources, fpga_cost, pvm_bram_law
    units = ("rdp", "pvm", "lut", "vcp", "sp", "fifo")
    law = {"rdp": lambda n: 1, "pvm": lambda n: 3 * n, "lut": lambda n: n,
           "vcp": lambda n: n - 1, "sp": lambda n: 1, "fifo": lambda n: n}
    pts = {n: {"units": {u: {"luts": 100 + 7 * law[u](n), "ffs": 50 + 2 * law[u](n),
                             # Banks below 256 voxels are distributed RAM: no block.
                             "brams": ((3 * n if n >= 16 else 0) if u == "pvm"
                                       else (n if u == "lut" else 1)),
                             "dsps": 4 * law[u](n) if u == "vcp" else 0} for u in units}}
           for n in (4, 8, 16, 32)}
    fit = fit_resources(pts)
    assert fit["units"]["vcp"]["dsps"]["b"] == pytest.approx(4.0)
    assert all(fit["units"][u][r]["max_rel_error"] < 1e-9 for u in units
               for r in ("luts", "ffs", "dsps"))
    c = fpga_cost(512, fit)
    # VCP DSPs: 4 per node, 511 nodes; LUT4s: 6 x 100 + 7 (1 + 3n + n + n - 1 + 1 + n).
    assert c["fpga_dsps"] == 4 * 511
    assert c["fpga_luts"] == 600 + 7 * (1 + 3 * 512 + 512 + 511 + 1 + 512)
    # Banks of 512^2 bytes need 128 blocks each: 3 x 512 x 128, plus the tables and SP.
    assert pvm_bram_law(512) == 3 * 512 * 128 and c["fpga_brams"] == 3 * 512 * 128 + 512 + 4
    assert pvm_bram_law(8) == 0 and pvm_bram_law(16) == 48 and pvm_bram_law(64) == 3 * 64 * 2
    assert fit["units"]["pvm"]["brams"]["max_rel_error"] < 1e-9
    assert c["extrapolated"] and not fpga_cost(16, fit)["extrapolated"]


def test_simulate_json_cost_gains_the_fitted_fpga_resources(tmp_path):
    from dse.config import load_machine
    from dse.rtl.fit import fit_resources, fpga_fields
    units = ("rdp", "pvm", "lut", "vcp", "sp", "fifo")
    pts = {n: {"units": {u: {"luts": 10 * n, "ffs": n, "brams": 1, "dsps": 0} for u in units}}
           for n in (4, 8)}
    path = tmp_path / "fit.json"
    path.write_text(json.dumps(fit_resources(pts)))
    cfg = load_machine(MODELS / "akashi92.yaml", [("volume.n", 8), ("pvm.count", 2)])
    counts, info = fpga_fields(cfg, path)
    # At n = 8 the four units with an n-law give 80 LUT4s each; the RDP and SP (a constant
    # law) the mean of 40 and 80; two pipelines.
    assert counts["fpga_luts"] == 2 * (4 * 80 + 2 * 60) and counts["fpga_brams"] == 2 * 6
    assert info["measured_n"] == [4, 8] and not info["extrapolated"]
    assert fpga_fields(cfg, tmp_path / "none.json") is None


def test_against_rtl_section_reads_the_committed_results():
    from dse.report.reproduce.against_rtl import against_rtl, load_rtl_results
    from dse.report.document import Document
    from dse.report.document import to_markdown
    res = load_rtl_results()
    assert {r["n"] for r in res["runs"]} >= {4, 8, 16, 32}
    assert all(r["cycles"] == r["model_cycles"] and r["image_max_abs_diff"] == 0
               for r in res["runs"])
    # The committed variants (continuous, split banks, spans, folded, ...) hold too.
    names = {v["name"] for v in res["variants"]}
    assert {"spans", "continuous", "continuous, split banks"} <= names
    assert {v["n"] for v in res["variants"]} == {8, 16}
    assert all(v["cycles"] == v["model_cycles"] and v["image_max_abs_diff"] == 0
               for v in res["variants"])
    # Every simulation with a synthesis is of the same design (its Verilog's hash).
    assert all(r["synth"]["verilog_sha256"] == r["verilog_sha256"]
               for r in res["runs"] if "synth" in r)
    doc = Document("t")
    against_rtl(doc, res)
    md = to_markdown(doc, contents=False)
    assert "## Against RTL" in md
    assert md.count("| yes |") == len(res["runs"]) + len(res["variants"])
    empty = Document("t")
    against_rtl(empty, {"runs": [], "fit": None})
    assert "No register-transfer results" in to_markdown(empty, contents=False)


def test_ecp5_model_runs_on_the_twins_clock_by_hand():
    # models/akashi92-ecp5.yaml (python -m dse.bench.rtl --ecp5-model): every unit time is
    # the twin's clocks times one clock.  Its standard 64 x 64 view is RDP-bound: 4,096
    # pixels tested at 9 clocks and 2,213 rays handed over at 1 clock, 39,077 clocks.
    from dse.api import simulate
    from dse.config import load_machine
    cfg = load_machine(MODELS / "akashi92-ecp5.yaml")
    clock_ns = cfg.memory.cycle_ns
    assert cfg.rdp.pixel_test_ns == pytest.approx(9 * clock_ns)
    assert cfg.rdp.ray_setup_ns == cfg.lut.latency_ns == cfg.sp.pixel_ns == clock_ns
    r = simulate(cfg, None, fidelity="event")
    assert r.rays_dispatched == 2213 and r.bottleneck == "rdp"
    assert r.frame_time_ps == (64 * 64 * 9 + 2213) * round(clock_ns * 1000)
    # The clock is the routed Fmax the committed results give (reports/rtl/).
    from dse.bench.rtl import ecp5_clock
    from dse.report.reproduce.against_rtl import load_rtl_results
    fmax, _where = ecp5_clock({r_["n"]: r_ for r_ in load_rtl_results()["runs"]})
    assert clock_ns == round(1000.0 / fmax, 2)
