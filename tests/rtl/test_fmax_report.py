"""The Fmax study's report (reports/rtl/fmax.json, python -m dse.bench.rtl --fmax): its
table and medians by hand, and the committed rows complete and consistent."""

from __future__ import annotations

import json

from dse.bench.rtl import OUT, _median, fmax_table, merge_seeds

ROW = {"n": 8, "stages": 2, "seeds": [1, 2, 3], "fmax_mhz": [24.5, 22.25, None],
       "median_mhz": 23.375, "total": {"luts": 16122, "ffs": 3796, "brams": 18, "dsps": 62},
       "vcp": {"luts": 1346, "ffs": 233, "brams": 0, "dsps": 25}}


def test_median_and_table_by_hand():
    assert _median([24.5, 22.25, 30.0]) == 24.5 and _median([24.5, 22.25]) == 23.375
    assert _median([]) is None
    lines = fmax_table([ROW]).splitlines()
    assert lines[2] == ("| 8 | 2 | no | 24.50 (1), 22.25 (2), – (3) | 23.38 | 16,122 | 3,796 "
                        "| 62 | 1,346 | 233 |")
    # The retimed design of the same machine: a row of its own, after the others.
    lines = fmax_table([dict(ROW, retimed=True), ROW]).splitlines()
    assert lines[2].startswith("| 8 | 2 | no |") and lines[3].startswith("| 8 | 2 | yes |")


def test_seeds_of_one_design_filed_by_two_runs_are_merged():
    keys = ("fmax_mhz", "fmax_mhz_after_placement", "pnr_wall_s")
    old = dict(ROW, seeds=[1, 3], **dict(zip(keys, ([20.0, 22.0], [19.0, 21.0], [5, 6]))),
               verilog_sha256="a")
    new = dict(ROW, seeds=[2], **dict(zip(keys, ([30.0], [29.0], [7]))), verilog_sha256="a")
    m = merge_seeds(old, new)
    assert m["seeds"] == [1, 2, 3] and m["fmax_mhz"] == [20.0, 30.0, 22.0]
    assert m["pnr_wall_s"] == [5, 7, 6] and m["median_mhz"] == 22.0
    # Another design (the hash differs): the new row replaces the old.
    assert merge_seeds(dict(old, verilog_sha256="b"), new) is new


def test_committed_fmax_rows_are_complete_and_their_medians_right():
    rows = json.loads((OUT / "fmax.json").read_text())["rows"]
    got = {(r["n"], r["stages"]) for r in rows if not r.get("retimed")}
    # n = 8 at every stage count was run with three seeds (docs/rtl.md says what else).
    assert {(8, 1), (8, 2), (8, 3)} <= got
    for r in rows:
        assert len(r["seeds"]) == len(r["fmax_mhz"]) == len(set(r["seeds"]))
        routed = [x for x in r["fmax_mhz"] if x is not None]
        assert r["median_mhz"] == _median(routed)
        assert len(r["verilog_sha256"]) == 64 and r["vcp"]["dsps"] > 0
    by = {(r["n"], r["stages"]): r for r in rows if not r.get("retimed")}
    assert all(len(by[8, s]["seeds"]) == 3 for s in (1, 2, 3))
    # One design a stage count: the hashes differ.
    assert len({r["verilog_sha256"] for r in rows}) == len(rows)


def test_critical_path_of_a_nextpnr_report_by_hand():
    from dse.rtl.synth import critical_path

    def step(kind, a, b, ns):
        return {"type": kind, "delay": ns, "from": {"cell": a}, "to": {"cell": b}}
    # A path from a FIFO register through the VCP's logic into its stage register:
    # 0.5 + 1.25 + 0.75 + 2.0 = 4.5 ns, of which 1.25 + 2.0 routing.
    report = {"critical_paths": [{"path": [
        step("clk-to-q", "fifo_lut_vcp.slot0", "fifo_lut_vcp.slot0", 0.5),
        step("routing", "fifo_lut_vcp.slot0", "vcp.lut1", 1.25),
        step("logic", "vcp.lut1", "vcp.lut1", 0.75),
        step("routing", "vcp.lut1", "vcp.l0s0n0", 2.0)]}]}
    assert critical_path(report) == {
        "from": "fifo_lut_vcp.slot0", "to": "vcp.l0s0n0", "units": ["fifo_lut_vcp", "vcp"],
        "delay_ns": 4.5, "routing_ns": 3.25}
    assert critical_path({"critical_paths": []}) is None
    # Under the host bus (dse/rtl/shell.py) the cells are named machine.<unit>....
    shell = {"critical_paths": [{"path": [
        step("clk-to-q", "machine.fifo_vcp_sp.count_Q", "machine.fifo_vcp_sp.count_Q", 0.5),
        step("routing", "machine.fifo_vcp_sp.count_Q", "machine.rdp.o0_Q", 3.0)]}]}
    assert critical_path(shell)["units"] == ["fifo_vcp_sp", "rdp"]


def test_every_design_of_the_fmax_study_is_one_the_twin_builds():
    # Each stage count's design in whole clocks: a level's latency one clock a stage
    # (the bench's 50 ns clock), so the stages divide it; 1 stage is the bench's design.
    from dse.bench.rtl import PINNED, _inputs, fmax_sets
    from dse.rtl.clocks import rtl_clocks
    assert fmax_sets(1)[1] == "vcp.node_latency_ns=50" and "vcp.node_latency_ns=50" in PINNED
    for stages in (1, 2, 3):
        cfg, *_ = _inputs(8, 32, fmax_sets(stages))
        assert cfg.vcp.node_pipeline_stages == stages
        c = rtl_clocks(cfg)                       # raises InputError when refused
        assert c.vcp_node_latency == stages
