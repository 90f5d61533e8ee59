"""Calibration files: bad priors, unknown keys and bad uncertainties are exit-2 errors."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml


#: The repository (the shipped examples are listed at collection time).
_ROOT = Path(__file__).resolve().parents[2]
#: A small valid calibration (no sampling happens in this file), less its model.
_GOOD = {
    "parameters": {"rdp.ray_setup_ns": {"prior": "uniform", "low": 10, "high": 200},
                   "vcp.node_latency_ns": {"prior": "loguniform", "low": 10, "high": 400}},
    "observations": [
        {"set": {"screen.width": 32, "screen.height": 32, "volume.n": 32},
         "frame_time_s": 1.0e-4, "sigma_s": 1.0e-6}],
    "walkers": 8, "steps": 100, "seed": 1,
}


@pytest.fixture
def good(models_dir) -> dict:
    """A small valid calibration on the paper's model, as plain data (a fresh copy)."""
    return {"schema_version": 1, "model": str(models_dir / "akashi92.yaml"),
            **copy.deepcopy(_GOOD)}


def _write(tmp_path, data, name="cal.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _edit(good: dict, **changes):
    """``good`` with dotted-path edits (``a__b`` is key b in a); None deletes the key."""
    data = copy.deepcopy(good)
    for dotted, value in changes.items():
        node = data
        parts = dotted.split("__")
        for part in parts[:-1]:
            node = node[int(part)] if isinstance(node, list) else node[part]
        last = parts[-1]
        if isinstance(node, list):
            node[int(last)] = value
        elif value is None:
            node.pop(last, None)
        else:
            node[last] = value
    return data


def _err_of(tmp_path, run_dse, data, command="validate"):
    path = _write(tmp_path, data)
    argv = [command, str(path)] + (["--out", str(tmp_path / "out"), "--quiet"]
                                   if command == "calibrate" else [])
    code, out, err = run_dse(*argv)
    return code, err


UR = "parameters__rdp.ray_setup_ns"


@pytest.mark.parametrize("changes, needle", [
    # priors
    ({UR: {"prior": "uniform", "low": 200, "high": 10}},
     "parameters.rdp.ray_setup_ns.low = 200.0: must be < high = 10.0 (low above high)"),
    ({UR: {"prior": "uniform", "low": 50, "high": 50}}, "(zero width)"),
    ({UR: {"prior": "normal", "mean": 50, "sd": 0}}, "parameters.rdp.ray_setup_ns.sd = 0"),
    ({UR: {"prior": "truncnormal", "mean": 50, "sd": -1, "low": 0}}, "sd = -1.0: must be > 0"),
    ({UR: {"prior": "loguniform", "low": 0, "high": 10}}, "must be > 0 for prior: loguniform"),
    ({UR: {"prior": "uniform", "low": 10}}, "parameters.rdp.ray_setup_ns.high: is required"),
    ({UR: {"prior": "normal", "mean": 50, "sd": 5, "low": 0}}, "use prior: truncnormal"),
    ({UR: {"prior": "truncnormal", "mean": 50, "sd": 5}}, "needs low, high or both"),
    ({UR: {"prior": "uniform", "low": 10, "high": 20, "sd": 3}}, "belongs to the normal"),
    ({UR: {"prior": "gamma", "low": 10, "high": 20}}, "must be one of"),
    ({UR: {"prior": "truncnormal", "mean": 0, "sd": 1, "low": 1000, "high": 1001}},
     "no representable probability"),
    # a bound outside the key's own valid range
    ({"parameters__vcp.node_latency_ns": {"prior": "uniform", "low": -5, "high": 100}},
     "parameters.vcp.node_latency_ns.low = -5.0: is not a valid value of vcp.node_latency_ns"),
    # unknown keys
    ({"walkerz": 8}, "walkerz = 8: unknown key (allowed keys here:"),
    ({"parameters__rdp.ray_setup": {"prior": "uniform", "low": 1, "high": 2}},
     "parameters.rdp.ray_setup: is not a machine config key; did you mean rdp.ray_setup_ns"),
    ({"parameters__vcp.node_pipeline_stages": {"prior": "uniform", "low": 1, "high": 4}},
     "is not a continuous (float) key"),
    ({"observations__0__set": {"screen.widht": 32}},
     "observations[0].set.screen.widht: is not a machine config key; did you mean screen.width"),
    ({"observations__0__sigma": 1e-6}, "observations[0].sigma = 1e-06: unknown key"),
    ({"parameters__rdp.ray_setup_ns__prior_kind": "x"}, "unknown key"),
    # uncertainties
    ({"observations__0__sigma_s": 0.0},
     "observations[0].sigma_s = 0.0: must be > 0 (an observation needs a positive uncertainty)"),
    ({"observations__0__sigma_s": -1e-6}, "observations[0].sigma_s = -1e-06: must be > 0"),
    ({"observations__0__sigma_s": None, "observations__0__sigma_rel": 0.0},
     "observations[0].sigma_rel = 0.0: must be > 0"),
    ({"observations__0__sigma_s": None}, "needs exactly one uncertainty"),
    ({"observations__0__sigma_rel": 0.01}, "needs exactly one uncertainty"),
    # measured quantities
    ({"observations__0__frame_time_s": -1.0}, "observations[0].frame_time_s = -1.0: must be > 0"),
    ({"observations__0__frames_per_s": 30.0}, "needs exactly one measured quantity"),
    ({"observations__0__frame_time_s": None, "observations__0__unit_time_s": 5e-8},
     "observations[0].unit: is required with unit_time_s"),
    ({"observations__0__frame_time_s": None, "observations__0__frames_per_s": 30.0},
     "is in seconds, but frames_per_s is a rate"),
    # the rest of the file
    ({"observations__0__set": {"screen.width": 0}},
     "observations[0].set.screen.width = 0: must be >= 1"),
    ({"observations__0__set": {"rdp.ray_setup_ns": 5.0}}, "is a free parameter"),
    ({"observations": []}, "observations"),
    ({"parameters": {}}, "parameters"),
    ({"fidelity": "quantum"}, "fidelity = 'quantum': must be one of event, analytic"),
    ({"walkers": 3}, "walkers = 3: must be >= 4 (an ensemble sampler needs at least twice"),
    ({"walkers": 5, "parameters__lut.latency_ns":
      {"prior": "uniform", "low": 1, "high": 50}}, "walkers = 5: must be >= 6"),
    ({"burn": 100}, "burn = 100: must be < steps = 100"),
    ({"convergence": {"tau_multiple": 10}}, "convergence.tau_multiple = 10"),
    ({"model": "no-such-model.yaml"}, "model = 'no-such-model.yaml': file not found"),
    ({"scene": "no-such-scene.yaml"}, "scene = 'no-such-scene.yaml': file not found"),
    ({"predict": {"axes": {"memory.cycle_ns": []}}}, "predict.axes.memory.cycle_ns"),
    ({"predict": {"points": []}}, "predict: needs points"),
    ({"predict": [{"set": {"rdp.ray_setup_ns": 3}}]}, "predictions draw it from the posterior"),
    ({"predict": {"quantity": "unit_time_s", "points": [{"set": {}}]}}, "predict.unit"),
])
@pytest.mark.parametrize("command", ["validate", "calibrate"])
def test_bad_calibration_exits_2_with_one_clear_line(tmp_path, changes, needle, command, good,
                                                     run_dse):
    code, err = _err_of(tmp_path, run_dse, _edit(good, **changes), command)
    assert code == 2, err
    assert needle in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()   # nothing written for bad input


def test_fidelity_accepts_whatever_the_tiers_define(tmp_path, monkeypatch, good, run_dse):
    import dse.tiers.dispatch as dispatch
    monkeypatch.setattr(dispatch, "FIDELITIES", dispatch.FIDELITIES + ("future-tier",))
    code, err = _err_of(tmp_path, run_dse, _edit(good, fidelity="future-tier"))
    assert code == 0, err


def test_good_file_validates_as_a_calibration(tmp_path, good, run_dse):
    code, out, err = run_dse("validate", str(_write(tmp_path, good)))
    assert code == 0, err
    assert "ok (calibration)" in out


def test_open_bound_at_the_edge_of_a_keys_range_is_accepted(tmp_path, good, run_dse):
    # vcp.node_latency_ns must be > 0: a uniform prior from 0 has zero mass at 0 exactly.
    data = _edit(good, **{"parameters__vcp.node_latency_ns": {"prior": "uniform", "low": 0,
                                                              "high": 100}})
    code, _, err = run_dse("validate", str(_write(tmp_path, data)))
    assert code == 0, err


def test_predict_list_and_scenes_relative_to_the_file(tmp_path, good, scenes_dir, run_dse):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "s.yaml").write_text((scenes_dir / "close-oblique.yaml").read_text())
    data = _edit(good, scene="scenes/s.yaml",
                 observations__0__set={"screen.width": 32, "screen.height": 32})
    data["predict"] = [{"set": {"memory.cycle_ns": 50}, "label": "fast", "published": 0.01},
                       {"set": {}, "scene": "standard"}]
    code, _, err = run_dse("validate", str(_write(tmp_path, data)))
    assert code == 0, err


@pytest.mark.parametrize("path", sorted((_ROOT / "sweeps" / "calibrate").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_shipped_examples_validate(path, run_dse):
    code, out, err = run_dse("validate", str(path))
    assert code == 0, err
    assert "(calibration)" in out
