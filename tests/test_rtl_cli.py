"""``dse rtl``: its files and JSON, and the inputs it refuses (exit status 2)."""

from __future__ import annotations

import json
import sys

import numpy as np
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
    img = read_image(out / "frame.exr")
    assert img.shape == (5, 6, 3) and img.max() > 0
    assert read_image(out / "frame.png").shape == (5, 6, 3)


@pytest.mark.parametrize("over, key", [
    (["volume.n=64"], "volume.n"),
    (["screen.width=65"], "screen.width"),
    (["vmu.interpolation=continuous"], "vmu.interpolation"),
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
