"""``dse rtl``: its files and JSON, and the inputs it refuses (exit status 2)."""

from __future__ import annotations

import json
import sys

import pytest

from dse.io.images import read_image


def test_rtl_writes_verilog_frame_and_json(tmp_path, dse_rtl, scenes_dir):
    out = tmp_path / "twin"
    code, stdout, err = dse_rtl("--scene", scenes_dir / "rtl-parallel.yaml", "--set", "volume.n=4",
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
    (["vcp.datapath_bits=17"], "vcp.datapath_bits"),
])
def test_rtl_refuses_what_it_does_not_build(tmp_path, dse_rtl, scenes_dir, over, key):
    base = ["volume.n=8", "screen.width=8", "screen.height=8"]
    sets = [a for o in base + over for a in ("--set", o)]
    code, stdout, err = dse_rtl("--scene", scenes_dir / "rtl-parallel.yaml", *sets,
                                "--out", tmp_path / "x")
    assert code == 2 and key in err and "Traceback" not in err
    assert not (tmp_path / "x" / "rtl.json").exists()


def test_rtl_without_amaranth_names_the_install_command(tmp_path, dse_rtl, monkeypatch):
    monkeypatch.setitem(sys.modules, "amaranth", None)
    code, stdout, err = dse_rtl("--set", "volume.n=8", "--set", "screen.width=8",
                                "--set", "screen.height=8", "--out", tmp_path / "x")
    assert code == 2 and "pip install -e '.[rtl]'" in err
