"""The committed sweeps: every one validates, the paper's axes are covered, each point of the
comparison sweeps is exactly its model file, and the sweep cache keeps streams that differ
in per-ray costs apart."""

from __future__ import annotations

import sqlite3

import pytest

from dse.api import simulate
from dse.cli import main
from dse.config import MachineConfig, load_machine
from dse.sweep.spec import load_sweep, plan_points


def _strip(cfg: MachineConfig) -> dict:
    d = cfg.model_dump(mode="json")
    d.pop("description")
    return d


@pytest.mark.parametrize("name", ["variants.yaml", "variants-512.yaml"])
def test_every_sweep_point_is_its_model_file(name, models_dir, sweeps_dir):
    spec = load_sweep(sweeps_dir / name)
    seen = set()
    for p in plan_points(spec):
        cfg = MachineConfig.model_validate_json(p.config_json)
        model = load_machine(models_dir / f"{cfg.name}.yaml")
        assert _strip(cfg) == _strip(model), cfg.name
        seen.add(cfg.name)
    if name == "variants.yaml":
        # Every model file whose volume memory holds the largest scene (128^3 blobs) is in
        # the comparison, on every scene; akashi92-ecp5 (the RTL twin, n = 16) holds none.
        fits = {p.stem for p in models_dir.glob("*.yaml") if load_machine(p).volume.n >= 128}
        assert seen == fits and "akashi92-ecp5" not in fits
        assert spec.candidates == len(seen) * len(spec.scenes)
        assert "image_error" in spec.outputs


def test_the_technology_sweep_pairs_rdps_with_pipelines(sweeps_dir):
    spec = load_sweep(sweeps_dir / "tech.yaml")
    pts = [MachineConfig.model_validate_json(p.config_json) for p in plan_points(spec)]
    assert pts and all(c.rdp.count in (1, c.pvm.count) for c in pts)


@pytest.mark.parametrize("fidelity", ["vector", "analytic"])
def test_a_sweep_keeps_skewed_and_triplicated_streams_apart(tmp_path, fidelity, models_dir):
    # vector: both kinds of point use a cached stream (the cache key must tell them
    # apart); analytic: the skewed point must not be timed from the ray counts alone.
    from dse.sweep import run_sweep
    f = tmp_path / "s.yaml"
    f.write_text(f"""schema_version: 1
name: skew-cache
model: {models_dir / 'akashi92.yaml'}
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


def test_dse_validate_checks_every_committed_sweep(capsys, root_dir):
    files = sorted(str(p) for p in (root_dir / "sweeps").glob("*.yaml"))
    assert len(files) >= 3
    assert main(["validate", *files]) == 0
    out = capsys.readouterr().out
    # sweeps/ also holds the example searches (dse optimize), which validate as searches.
    searches = [f for f in files if f.rsplit("/", 1)[-1].startswith("search-")]
    assert out.count("ok (sweep)") == len(files) - len(searches)
    assert out.count("ok (search)") == len(searches)


def test_committed_sweeps_cover_the_papers_axes_on_two_scenes(root_dir):
    spec = load_sweep(root_dir / "sweeps" / "paper-axes.yaml")
    pts = list(plan_points(spec))
    seen = {k: {p.values[k] for p in pts} for k in spec.value_keys}
    assert {64, 512} <= seen["volume.n"]
    assert min(seen["memory.cycle_ns"]) == 25 and max(seen["memory.cycle_ns"]) == 190
    assert len(seen["vcp.node_latency_ns"]) > 1 and len(seen["vcp.node_pipeline_stages"]) > 1
    assert seen["rdp.culling"] == {True, False}
    assert {"discrete", "continuous"} <= seen["vmu.interpolation"]
    assert len({p.scene_index for p in pts}) >= 2
    assert len({p.config_hash for p in pts}) == len(pts)   # every point a distinct question
