"""The twin's committed results (reports/rtl/): cycles and images as the model's and the
emulator's, one design per simulation and synthesis, the report section that reads them,
and the ECP5 model built on their clock."""

from __future__ import annotations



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
    assert md.count("| yes |") == (len(res["runs"]) + len(res["variants"])
                                   + len(res["regimes"]["regimes"]))
    empty = Document("t")
    against_rtl(empty, {"runs": [], "fit": None})
    assert "No register-transfer results" in to_markdown(empty, contents=False)


def test_committed_regimes_are_exact_and_shown_in_the_report():
    # reports/rtl/regimes.json (python -m dse.rtl.regimes): every regime at n = 8 and 16,
    # discrete and continuous; each frame's cycles, counters and image the model's and
    # the emulator's, and the model's bottleneck the one the regime is built to have.
    from dse.report.document import Document, to_markdown
    from dse.report.reproduce.against_rtl import against_rtl, load_rtl_results
    from dse.rtl.regimes import REGIMES
    res = load_rtl_results()
    entries = res["regimes"]["regimes"]
    want = {name: b for name, _over, b in REGIMES}
    assert {(e["n"], e["interpolation"], e["name"]) for e in entries} == {
        (n, i, name) for n in (8, 16) for i in ("discrete", "continuous") for name in want}
    for e in entries:
        assert e["cycles"] == e["model_cycles"] and e["units_equal"], e
        assert e["image_max_abs_diff"] == 0 and e["bottleneck_model"] == want[e["name"]], e
    doc = Document("t")
    against_rtl(doc, res)
    md = to_markdown(doc, contents=False)
    assert md.count("| yes | equal | 0 |") == len(entries) and "regimes.json" in md


def test_ecp5_models_own_design_meets_its_clock(models_dir):
    # reports/rtl/akashi92-ecp5.json (python -m dse.bench.rtl --ecp5): the design of
    # models/akashi92-ecp5.yaml itself, retimed, simulated exactly and placed and routed
    # with three placer seeds, each of which meets the file's 50 ns (20 MHz) clock.
    import json

    from dse.bench.rtl import OUT
    from dse.config import load_machine
    cfg = load_machine(models_dir / "akashi92-ecp5.yaml")
    e = json.loads((OUT / "akashi92-ecp5.json").read_text())
    assert cfg.rtl.retimed and e["clock_ns"] == cfg.rtl.clock_ns == 50
    assert e["equal"] and e["cycles"] == e["model_cycles"] and e["image_max_abs_diff"] == 0
    s = e["synth"]
    assert s["verilog_sha256"] == e["verilog_sha256"] and "synth_error" not in e
    fmax = [x["fmax_mhz"] for x in s["seeds"]]
    assert [x["seed"] for x in s["seeds"]] == [1, 2, 3] and all(fmax), fmax
    assert min(fmax) >= 1000.0 / cfg.rtl.clock_ns and s["clock_met_median"]
    assert s["median_mhz"] == sorted(fmax)[1]
    # It fits one LFE5U-85F (its utilisation, nextpnr's, below the device's counts).
    assert all(used <= avail for used, avail in s["utilisation"].values())
    # "Against RTL" of dse reproduce says so.
    from dse.report.document import Document, to_markdown
    from dse.report.reproduce.against_rtl import against_rtl, load_rtl_results
    doc = Document("t")
    against_rtl(doc, load_rtl_results())
    md = to_markdown(doc, contents=False)
    assert f"median {s['median_mhz']:.2f} MHz: its clock of 50 ns (20 MHz) is met" in md


def test_ecp5_model_is_the_papers_regime_in_whole_clocks(models_dir):
    # models/akashi92-ecp5.yaml: a 50 ns clock (20 MHz, below the committed routed Fmax
    # of every n), the paper's 100 ns memory as 2 clocks, every other unit time a whole
    # number of clocks.  Its standard 64 x 64 view of the 16^3 volume is PVM-bound: 2,069
    # rays of 2 clocks keep the memory busy 4,138 of the frame's 4,167 clocks, and the RDP
    # (1 clock a ray, 2 a row) waits on it.
    from dse.api import simulate
    from dse.config import load_machine
    from dse.rtl.clocks import rtl_clocks
    cfg = load_machine(models_dir / "akashi92-ecp5.yaml")
    c = rtl_clocks(cfg)
    assert (c.clock_ps, c.memory_cycle, c.ray_setup, c.span_setup) == (50_000, 2, 1, 2)
    r = simulate(cfg, None, fidelity="event")
    assert r.rays_dispatched == 2069 and r.bottleneck == "pvm"
    assert r.units["pvm"].busy_ps == 2069 * 2 * 50_000
    assert r.frame_time_ps == 4167 * 50_000
    assert r.units["rdp"].blocked_ps > 0
    assert r.frame_time_ps % 50_000 == 0
    # The clock is below every routed Fmax committed in reports/rtl/.
    from dse.report.reproduce.against_rtl import load_rtl_results
    routed = [x for run in load_rtl_results()["runs"]
              for x in ((run.get("synth") or {}).get("fmax_mhz"),
                        (run.get("synth_nodsp") or {}).get("fmax_mhz")) if x]
    assert routed and 1000.0 / cfg.rtl.clock_ns <= min(routed)
    # ... and below every placer seed's routed Fmax of the 1-stage designs (the ones
    # its VCP has) in the Fmax study.
    import json
    from dse.bench.rtl import OUT
    seeds = [x for r in json.loads((OUT / "fmax.json").read_text())["rows"]
             if r["stages"] == cfg.vcp.node_pipeline_stages for x in r["fmax_mhz"] if x]
    assert len(seeds) >= 3 and 1000.0 / cfg.rtl.clock_ns <= min(seeds)


def test_committed_results_are_of_the_present_design():
    # The committed n = 4 design elaborated again (python -m dse.bench.rtl --check does
    # every one, in minutes): its Verilog's hash is the one its simulation and synthesis
    # carry, so the committed resources and Fmax are of this code's hardware.  The Fmax
    # study's plain 1-stage rows are the bench's designs at the same n (VCP stages 1 is
    # the default), so they carry the same hash; its retimed rows do not.
    import json
    from dse.bench.rtl import OUT, SCENES, _inputs
    from dse.rtl.run import elaborate, verilog_sha256
    cfg, _applied, _path, scene, vol = _inputs(4, 32)
    *_, vtext = elaborate(cfg, scene, vol, f"models/scenes/{SCENES[4]}")
    n4 = json.loads((OUT / "n4.json").read_text())
    assert n4["verilog_sha256"] == n4["synth"]["verilog_sha256"] == verilog_sha256(vtext)
    assert n4["synth"]["fmax_mhz"] and n4["synth"]["top"].startswith("machine_top")
    rows = json.loads((OUT / "fmax.json").read_text())["rows"]
    for r in rows:
        if r["stages"] == 1 and (OUT / f"n{r['n']}.json").exists():
            run = json.loads((OUT / f"n{r['n']}.json").read_text())
            # The retimed row is another design of the same machine (rtl.retimed).
            same = r["verilog_sha256"] == run["verilog_sha256"]
            assert same != bool(r.get("retimed")), (r["n"], r.get("retimed"))


def test_committed_results_name_no_path_of_the_machine_they_were_made_on():
    # A user's clone has only the project: every path named in reports/rtl/ (a word of
    # a string value with a slash in it) is relative and stays inside the project, as the
    # commands that made them print.  An absolute path, or one that climbs out with "..",
    # names the machine the results were made on.
    import json
    import re
    from dse.bench.rtl import OUT

    def strings(x):
        if isinstance(x, str):
            yield x
        elif isinstance(x, dict):
            for k, v in x.items():
                yield k
                yield from strings(v)
        elif isinstance(x, list):
            for v in x:
                yield from strings(v)
    for f in sorted(OUT.glob("*.json")):
        for s in strings(json.loads(f.read_text())):
            for word in re.split(r"[\s,;()'\"`=]+", s):
                if "/" in word.strip("/"):
                    assert not word.startswith(("/", "~")), (f.name, word)
                    assert ".." not in word.split("/"), (f.name, word)
