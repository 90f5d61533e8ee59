"""The twin's resource fit (``dse.rtl.fit``): exact laws recovered, the memory's block RAMs
extrapolated, and the fitted FPGA resources in ``dse simulate --json``."""

from __future__ import annotations

import json

import pytest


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
    # What no unit holds (the counters, the host bus): 300 LUT4s and 200 flip-flops at
    # every n, in the total only.
    for p in pts.values():
        p["total"] = {r: sum(v[r] for v in p["units"].values()) for r in
                      ("luts", "ffs", "brams", "dsps")}
        p["total"]["luts"] += 300
        p["total"]["ffs"] += 200
    fit = fit_resources(pts)
    assert fit["units"]["top"]["luts"]["a"] == pytest.approx(300)
    assert fit["units"]["top"]["ffs"]["a"] == pytest.approx(200)
    # Exact laws: the totals too are predicted without error at every measured n.
    assert all(v < 1e-9 for v in fit["total_max_rel_error"].values())
    assert fit["units"]["vcp"]["dsps"]["b"] == pytest.approx(4.0)
    assert all(fit["units"][u][r]["max_rel_error"] < 1e-9 for u in units
               for r in ("luts", "ffs", "dsps"))
    c = fpga_cost(512, fit)
    # VCP DSPs: 4 per node, 511 nodes; LUT4s: 6 x 100 + 7 (1 + 3n + n + n - 1 + 1 + n),
    # plus the 300 outside the units.
    assert c["fpga_dsps"] == 4 * 511
    assert c["fpga_luts"] == 600 + 7 * (1 + 3 * 512 + 512 + 511 + 1 + 512) + 300
    # Banks of 512^2 bytes need 128 blocks each: 3 x 512 x 128, plus the tables and SP.
    assert pvm_bram_law(512) == 3 * 512 * 128 and c["fpga_brams"] == 3 * 512 * 128 + 512 + 4
    assert pvm_bram_law(8) == 0 and pvm_bram_law(16) == 48 and pvm_bram_law(64) == 3 * 64 * 2
    assert fit["units"]["pvm"]["brams"]["max_rel_error"] < 1e-9
    assert c["extrapolated"] and not fpga_cost(16, fit)["extrapolated"]


def test_simulate_json_cost_gains_the_fitted_fpga_resources(tmp_path, models_dir):
    from dse.config import load_machine
    from dse.rtl.fit import fit_resources, fpga_fields
    units = ("rdp", "pvm", "lut", "vcp", "sp", "fifo")
    pts = {n: {"units": {u: {"luts": 10 * n, "ffs": n, "brams": 1, "dsps": 0} for u in units}}
           for n in (4, 8)}
    path = tmp_path / "fit.json"
    path.write_text(json.dumps(fit_resources(pts)))
    cfg = load_machine(models_dir / "akashi92.yaml", [("volume.n", 8), ("pvm.count", 2)])
    counts, info = fpga_fields(cfg, path)
    # At n = 8 the four units with an n-law give 80 LUT4s each; the RDP and SP (a constant
    # law) the mean of 40 and 80; two pipelines.
    assert counts["fpga_luts"] == 2 * (4 * 80 + 2 * 60) and counts["fpga_brams"] == 2 * 6
    assert info["measured_n"] == [4, 8] and not info["extrapolated"]
    assert fpga_fields(cfg, tmp_path / "none.json") is None


def test_the_fit_is_read_once_per_file_version(tmp_path):
    # dse.api.simulate asks for the fit on every call: the file is read once, and again
    # only when it changes.
    import os
    from dse.rtl.fit import load_fit
    path = tmp_path / "fit.json"
    path.write_text(json.dumps({"n": [4, 8], "units": {}}))
    first = load_fit(path)
    assert first == {"n": [4, 8], "units": {}} and load_fit(path) is first
    path.write_text(json.dumps({"n": [4, 8, 16], "units": {}}))
    os.utime(path, ns=(1, 10 ** 18))                 # a modification time of its own
    assert load_fit(path)["n"] == [4, 8, 16]
    path.write_text("not json")
    os.utime(path, ns=(1, 2 * 10 ** 18))
    assert load_fit(path) is None and load_fit(tmp_path / "none.json") is None
