"""The committed comparison sweeps: each point is exactly its model file, and the sweep
cache keeps streams that differ in per-ray costs apart."""

from __future__ import annotations

import sqlite3

import pytest

from conftest import MODELS, ROOT
from dse.api import simulate
from dse.config import MachineConfig, load_machine
from dse.sweep.spec import load_sweep, plan_points

SWEEPS = ROOT / "sweeps"


def _strip(cfg: MachineConfig) -> dict:
    d = cfg.model_dump(mode="json")
    d.pop("description")
    return d


@pytest.mark.parametrize("name", ["variants.yaml", "variants-512.yaml"])
def test_every_sweep_point_is_its_model_file(name):
    spec = load_sweep(SWEEPS / name)
    seen = set()
    for p in plan_points(spec):
        cfg = MachineConfig.model_validate_json(p.config_json)
        model = load_machine(MODELS / f"{cfg.name}.yaml")
        assert _strip(cfg) == _strip(model), cfg.name
        seen.add(cfg.name)
    if name == "variants.yaml":
        # Every model file whose volume memory holds the largest scene (128^3 blobs) is in
        # the comparison, on every scene; akashi92-ecp5 (the RTL twin's n = 32) holds none.
        fits = {p.stem for p in MODELS.glob("*.yaml") if load_machine(p).volume.n >= 128}
        assert seen == fits and "akashi92-ecp5" not in fits
        assert spec.candidates == len(seen) * len(spec.scenes)
        assert "image_error" in spec.outputs


def test_the_technology_sweep_pairs_rdps_with_pipelines():
    spec = load_sweep(SWEEPS / "tech.yaml")
    pts = [MachineConfig.model_validate_json(p.config_json) for p in plan_points(spec)]
    assert pts and all(c.rdp.count in (1, c.pvm.count) for c in pts)


@pytest.mark.parametrize("fidelity", ["vector", "analytic"])
def test_a_sweep_keeps_skewed_and_triplicated_streams_apart(tmp_path, fidelity):
    # vector: both kinds of point use a cached stream (the cache key must tell them
    # apart); analytic: the skewed point must not be timed from the ray counts alone.
    from dse.sweep import run_sweep
    f = tmp_path / "s.yaml"
    f.write_text(f"""schema_version: 1
name: skew-cache
model: {MODELS / 'akashi92.yaml'}
scenes: [standard]
design: zip
axes:
  memory.organisation: [triplicated, skewed, triplicated]
  memory.copies: [3, 1, 3]
  volume.n: [32, 32, 32]
  vmu.nodes: [null, null, 8]
  screen.width: [40, 40, 40]
  screen.height: [40, 40, 40]
fidelity: {fidelity}
outputs: [timing]
""")
    run_sweep(f, tmp_path / "out", jobs=1, progress=False)
    con = sqlite3.connect(tmp_path / "out" / "results.sqlite")
    rows = con.execute("select config_json, frame_time_s, memory_bytes from points "
                       "order by point_index").fetchall()
    assert len(rows) == 3
    for config_json, frame_s, mem in rows:
        cfg = MachineConfig.model_validate_json(config_json)
        direct = simulate(cfg, fidelity=fidelity)
        assert frame_s == direct.frame_time_s and mem == direct.memory_bytes
    assert rows[1][1] > rows[0][1]           # the skewed memory's conflicts cost time
