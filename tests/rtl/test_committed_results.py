"""The twin's committed results (reports/rtl/): cycles and images as the model's and the
emulator's, one design per simulation and synthesis, the report section that reads them,
and the ECP5 model built on their clock."""

from __future__ import annotations

import pytest


def test_against_rtl_section_reads_the_committed_results():
    from dse.report.reproduce.against_rtl import against_rtl, load_rtl_results
    from dse.report.document import Document, to_markdown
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


def test_ecp5_model_runs_on_the_twins_clock_by_hand(models_dir):
    # models/akashi92-ecp5.yaml (python -m dse.bench.rtl --ecp5-model): every unit time is
    # the twin's clocks times one clock.  Its standard 64 x 64 view is RDP-bound: 4,096
    # pixels tested at 9 clocks and 2,213 rays handed over at 1 clock, 39,077 clocks.
    from dse.api import simulate
    from dse.config import load_machine
    cfg = load_machine(models_dir / "akashi92-ecp5.yaml")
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
