"""Sweep files: designs, axes, derived values, constraints, and validation before running."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dse.cli import main
from dse.errors import InputError
from dse.sweep.identity import canonical_json, point_hash, sha256_hex
from dse.sweep.spec import load_sweep, plan_points

#: A shipped scene, for the parameter lists built at collection time.
_CLOSE = Path(__file__).resolve().parents[2] / "models" / "scenes" / "close-oblique.yaml"


@pytest.fixture
def points(write_sweep):
    """``points(folder, body, **kw)``: (the loaded sweep, its planned points) of the sweep
    ``body`` written into ``folder`` (``kw`` as ``write_sweep`` takes them)."""
    def load(folder, body, **kw):
        spec = load_sweep(write_sweep(folder, body, **kw))
        return spec, list(plan_points(spec))
    return load


def test_grid_is_the_product_in_file_order_last_axis_fastest(tmp_path, points):
    _, pts = points(tmp_path, """
        axes:
          memory.cycle_ns: [50, 100]
          vcp.node_latency_ns: [40, 80, 160]
    """)
    got = [(p.values["memory.cycle_ns"], p.values["vcp.node_latency_ns"]) for p in pts]
    assert got == [(50.0, 40.0), (50.0, 80.0), (50.0, 160.0),
                   (100.0, 40.0), (100.0, 80.0), (100.0, 160.0)]
    assert [p.index for p in pts] == list(range(6))
    cfg = json.loads(pts[4].config_json)
    assert cfg["memory"]["cycle_ns"] == 100.0 and cfg["vcp"]["node_latency_ns"] == 80.0


def test_zip_pairs_values_and_needs_equal_lengths(tmp_path, points):
    _, pts = points(tmp_path, """
        design: zip
        axes:
          volume.n: [64, 128, 256]
          vmu.nodes: [16, 32, 64]
    """)
    assert [(p.values["volume.n"], p.values["vmu.nodes"]) for p in pts] == [
        (64, 16), (128, 32), (256, 64)]
    with pytest.raises(InputError, match=r"axes.vmu.nodes: has 2 values but axes.volume.n has 3"):
        points(tmp_path, """
            design: zip
            axes:
              volume.n: [64, 128, 256]
              vmu.nodes: [16, 32]
        """)


def test_ranges_hit_both_ends_exactly_and_round_for_integer_keys(tmp_path, points):
    _, pts = points(tmp_path, """
        design: zip
        axes:
          volume.n: {from: 64, to: 512, steps: 4, scale: log}
          memory.cycle_ns: {from: 25, to: 190, steps: 4}
        derived:
          vmu.nodes: volume.n
    """)
    assert [p.values["volume.n"] for p in pts] == [64, 128, 256, 512]
    assert [p.values["memory.cycle_ns"] for p in pts] == [25.0, 80.0, 135.0, 190.0]
    assert all(isinstance(p.values["volume.n"], int) for p in pts)


@pytest.mark.parametrize("design", ["random", "lhs", "sobol"])
def test_sampled_designs_are_reproducible_and_stay_in_range(tmp_path, design, points):
    body = f"""
        design: {design}
        samples: 40
        seed: 11
        axes:
          memory.cycle_ns: {{from: 25, to: 190, scale: log}}
          vcp.node_latency_ns: {{from: 20, to: 320}}
          vcp.node_pipeline_stages: [1, 2, 4, 8]
          volume.n: {{from: 64, to: 512}}
        derived:
          vmu.nodes: volume.n
    """
    _, a = points(tmp_path, body)
    _, b = points(tmp_path, body)
    assert [p.config_hash for p in a] == [p.config_hash for p in b]
    assert len(a) == 40
    for p in a:
        v = p.values
        assert 25 <= v["memory.cycle_ns"] <= 190 and 20 <= v["vcp.node_latency_ns"] <= 320
        assert v["vcp.node_pipeline_stages"] in (1, 2, 4, 8)
        assert isinstance(v["volume.n"], int) and 64 <= v["volume.n"] <= 512
    _, c = points(tmp_path, body.replace("seed: 11", "seed: 12"))
    assert [p.config_hash for p in a] != [p.config_hash for p in c]


def _sampled(design: str, samples: int, seed: int, ranges: dict) -> str:
    """The body of a sampled design over continuous ranges (key -> (from, to))."""
    axes = "".join(f"  {k}: {{from: {lo}, to: {hi}}}\n" for k, (lo, hi) in ranges.items())
    return f"design: {design}\nsamples: {samples}\nseed: {seed}\naxes:\n{axes}"


def test_latin_hypercube_puts_one_sample_in_each_stratum(tmp_path, points):
    _, pts = points(tmp_path, _sampled("lhs", 25, 3, {"memory.cycle_ns": (0.5, 25.5),
                                                     "vcp.node_latency_ns": (0.5, 25.5)}))
    for key in ("memory.cycle_ns", "vcp.node_latency_ns"):
        strata = sorted(int(p.values[key] - 0.5) for p in pts)
        assert strata == list(range(25))


def test_sobol_is_scipys_scrambled_sequence(tmp_path, points):
    from scipy.stats import qmc
    _, pts = points(tmp_path, _sampled("sobol", 8, 5, {"memory.cycle_ns": (10, 20)}))
    u = qmc.Sobol(1, rng=np.random.default_rng(5)).random_base2(3)[:, 0]
    assert [p.values["memory.cycle_ns"] for p in pts] == [10 + float(x) * 10 for x in u]


def test_derived_values_and_constraints_drop_points_leaving_index_gaps(
        tmp_path, points, small_sweep):
    spec, pts = points(tmp_path, small_sweep)
    assert spec.candidates == 80 and len(pts) == 60
    # close-oblique is 256 x 256 x 128: its points with n = 64 and 128 are dropped.
    close = [p for p in pts if p.scene_index == 1]
    assert {p.values["volume.n"] for p in close} == {256, 512}
    assert [p.index for p in close][:2] == [40 + 20, 40 + 21]
    assert all(p.values["vmu.nodes"] == p.values["volume.n"] for p in pts)


def test_derived_keys_see_earlier_ones_and_constants_are_allowed(tmp_path, points):
    _, pts = points(tmp_path, """
        axes:
          memory.cycle_ns: [80, 120]
        derived:
          sp.pixel_ns: memory.cycle_ns / 2
          rdp.ray_setup_ns: sp.pixel_ns + 5
          vmu.interpolation: continuous
          vmu.split_banks: true
          lut.latency_ns: 35
    """)
    v = pts[1].values
    assert (v["sp.pixel_ns"], v["rdp.ray_setup_ns"], v["vmu.interpolation"]) == (60.0, 65.0,
                                                                               "continuous")
    cfg = json.loads(pts[1].config_json)
    assert cfg["vmu"]["split_banks"] is True and cfg["lut"]["latency_ns"] == 35.0


def test_the_config_hash_is_sha256_of_the_documented_canonical_json(tmp_path, points):
    spec, pts = points(tmp_path, "axes:\n  memory.cycle_ns: [100]\n")
    p = pts[0]
    payload = {"config": json.loads(p.config_json), "scene": json.loads(spec.scenes[0].scene_json),
               "fidelity": "analytic", "outputs": ["timing"], "seed": 0}
    assert p.config_hash == sha256_hex(canonical_json(payload))
    assert p.config_hash == point_hash(p.config_json, spec.scenes[0].scene_json, "analytic",
                                       ("timing",), 0)


def test_an_integer_written_for_a_float_key_is_the_same_point(tmp_path, points):
    _, pts = points(tmp_path, "axes:\n  memory.cycle_ns: [100, 100.0]\n")
    assert pts[0].config_hash == pts[1].config_hash


def test_relative_paths_are_relative_to_the_sweep_file(tmp_path, monkeypatch, close_scene,
                                                       root_dir, write_sweep):
    folder = tmp_path / "deep" / "er"
    folder.mkdir(parents=True)
    rel_model = "../../m.yaml"
    (tmp_path / "m.yaml").write_text((root_dir / "models" / "akashi92.yaml").read_text())
    (tmp_path / "sc.yaml").write_text(close_scene.read_text())
    monkeypatch.chdir(root_dir)
    spec = load_sweep(write_sweep(folder, f"""
        model: {rel_model}
        scenes: [../../sc.yaml]
        axes:
          memory.cycle_ns: [100]
    """, model=None))
    assert spec.scenes[0].dims == (256, 256, 128)
    assert len(list(plan_points(spec))) == 1


# -- every problem is found before anything runs, with its index, key and rule ---------------

@pytest.mark.parametrize("body, needle", [
    ("axes:\n  memory.cycle_ns: [100, 120, -5]\n",
     r"s.yaml: point 2: memory.cycle_ns = -5.0: must be > 0\S* \(point 2 is memory.cycle_ns=-5.0"),
    ("axes:\n  vmu.nodes: [256, 512]\nderived:\n  volume.n: 256\n",
     r"point 1: vmu.nodes = 512: must be <= volume.n = 256"),
    (f"scenes: [standard, {_CLOSE}]\naxes:\n  volume.n: [512, 128]\nderived:\n"
     "  vmu.nodes: volume.n\n",
     r"point 3: volume = \[256, 256, 128\]: the scene's volume is 256x256x128 voxels, larger"),
    ("axes:\n  vmu.nodes: [2, 4]\nderived:\n  volume.n: vmu.nodes / 3\n",
     r"point 0: volume.n = 0.666.*: must be an integer"),
    ("axes:\n  memory.cycle_ns: [1, 0]\nderived:\n  sp.pixel_ns: 10 / memory.cycle_ns\n",
     r"point 1: derived.sp.pixel_ns = '10 / memory.cycle_ns': cannot be evaluated: .*division"),
    ("axes:\n  memory.cycle_ns: [1]\nconstraints: ['memory.cycle_ns + 1']\n",
     r"point 0: constraints\[0\] = 'memory.cycle_ns \+ 1': must give true or false, gave 2.0"),
    ("axes:\n  memory.cycle_ns: [1]\nconstraints: ['vmu.nodes < volume.n']\n",
     r"point 0: constraints\[0\].*cannot be evaluated"),
])
def test_a_bad_point_stops_the_sweep_naming_index_key_and_rule(tmp_path, body, needle, write_sweep):
    spec = load_sweep(write_sweep(tmp_path, body, model=None))
    with pytest.raises(InputError, match=needle):
        list(plan_points(spec))


@pytest.mark.parametrize("body, needle", [
    ("axes:\n  memory.cycle_nss: [1]\n",
     r"axes.memory.cycle_nss: is not a machine config key; did you mean memory.cycle_ns"),
    ("axes:\n  memory.cycle_ns: 100\n", r"axes.memory.cycle_ns = 100: must be a list of values "
     r"or a range"),
    ("axes:\n  memory.cycle_ns: [1, [2]]\n", r"axes.memory.cycle_ns\[1\] = \[2\]: must be a num"),
    ("axes:\n  memory.cycle_ns: []\n", r"axes.memory.cycle_ns = \[\]: needs at least one value"),
    ("axes:\n  rdp.culling: {from: 0, to: 1, steps: 2}\n", r"is a bool key, so it takes a list"),
    ("axes:\n  memory.cycle_ns: {from: 25, to: 190}\n",
     r"axes.memory.cycle_ns.steps: is required with design: grid"),
    ("axes:\n  memory.cycle_ns: {from: 0, to: 190, steps: 3, scale: log}\n",
     r"axes.memory.cycle_ns.from = 0.0: must be > 0 for scale: log"),
    ("axes:\n  memory.cycle_ns: {from: 1, to: 2, step: 3}\n", r"step.*unknown key"),
    ("design: lhs\nseed: 1\naxes:\n  memory.cycle_ns: [1]\n",
     r"samples: is required with design: lhs"),
    ("design: sobol\nsamples: 8\naxes:\n  memory.cycle_ns: [1]\n",
     r"seed: is required with design: sobol"),
    ("samples: 8\naxes:\n  memory.cycle_ns: [1]\n", r"samples = 8: belongs to the sampled"),
    ("design: cube\naxes: {}\n", r"design = 'cube': must be one of"),
    ("axes:\n  memory.cycle_ns: [1]\nderived:\n  memory.cycle_ns: 2\n",
     r"derived.memory.cycle_ns: is also an axis"),
    ("axes: {}\nderived:\n  sp.pixel_ns: rdp.ray_setup_ns\n  rdp.ray_setup_ns: 3\n",
     r"derived.sp.pixel_ns = 'rdp.ray_setup_ns': refers to rdp.ray_setup_ns, which is derived"),
    ("axes: {}\nconstraints: ['vmu.nodez < 3']\n",
     r"constraints\[0\] = 'vmu.nodez < 3': refers to vmu.nodez, which is not a machine config "
     r"key; did you mean vmu.nodes"),
    ("axes: {}\nconstraints: ['import os']\n", r"constraints\[0\].*not a valid expression"),
    ("axes: {}\nfidelity: exact\n", r"fidelity = 'exact': must be one of .*analytic"),
    ("axes: {}\nscenes: [nowhere.yaml]\n", r"scenes\[0\] = 'nowhere.yaml': scene file not found"),
    ("model: nowhere.yaml\naxes: {}\n", r"model = 'nowhere.yaml': model file not found"),
    ("axes: {}\nexecutor: cluster\n", r"executor = 'cluster': must be local, serial or a dask"),
    ("axes: {}\noutputs: [timing, timing]\n", r"outputs.*lists an output twice"),
    ("axes:\n  volume.n: {from: 1, to: 100000, steps: 100000}\n  memory.cycle_ns: "
     "{from: 1, to: 2, steps: 1000}\n", r"gives 100,000,000 candidate points, more than"),
])
def test_bad_sweep_files_are_refused_with_the_key_and_rule(tmp_path, body, needle, write_sweep):
    with pytest.raises(InputError, match=needle):
        load_sweep(write_sweep(tmp_path, body, model=None))


def test_a_problem_in_the_base_model_names_the_model_file(tmp_path, write_sweep):
    bad = tmp_path / "bad-model.yaml"
    bad.write_text("memory:\n  cycle_nz: 3\n")
    with pytest.raises(InputError, match=r"bad-model.yaml: memory.cycle_nz = 3: unknown key"):
        load_sweep(write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [1]\n", model=bad))


def test_fidelity_names_come_from_the_tiers_one_definition(tmp_path, monkeypatch, write_sweep):
    import dse.tiers.dispatch as dispatch
    monkeypatch.setattr(dispatch, "FIDELITIES", dispatch.FIDELITIES + ("future-tier",))
    spec = load_sweep(write_sweep(tmp_path, "axes: {}\nfidelity: future-tier\n"))
    assert spec.fidelity == "future-tier"


def test_identity_ignores_name_and_executor_but_not_axes(tmp_path, write_sweep):
    a = load_sweep(write_sweep(tmp_path, "name: a\naxes:\n  memory.cycle_ns: [1]\n", "a.yaml"))
    b = load_sweep(write_sweep(tmp_path, "name: b\nexecutor: serial\naxes:\n  memory.cycle_ns: "
                                         "[1]\n", "b.yaml"))
    c = load_sweep(write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [2]\n", "c.yaml"))
    assert a.identity == b.identity != c.identity


# -- dse validate ---------------------------------------------------------------------------

def test_dse_validate_expands_points_and_reports_a_bad_one(tmp_path, capsys, write_sweep):
    path = write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [100, -1]\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "point 1: memory.cycle_ns = -1.0: must be > 0" in err
    assert len(err.strip().splitlines()) == 1
