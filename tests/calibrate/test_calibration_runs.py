"""Calibration runs: known parameters are recovered, intervals cover, bad chains are refused.

The synthetic observations are made by ``dse.api.simulate`` (the event tier, or the analytic
tier for the closed-form oracle), independently of the calibration's own fast path.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from scipy import stats

from dse.api import simulate
from dse.calibrate import calibrate
from dse.cli import main
from dse.config.calibration import calibration_from_data
from dse.config.load import machine_from_dict

#: A small machine whose closed form is exact (free span set-ups), so the analytic surrogate
#: of the calibration and the event model that made the data agree.
SMALL = {"volume.n": 32, "screen.width": 32, "screen.height": 32, "rdp.span_setup_ns": 0}


def _truth_value(overrides: dict, truth: dict, quantity="frame_time_s", unit=None,
                 fidelity="event") -> float:
    cfg = machine_from_dict({}, "(defaults)", list({**overrides, **truth}.items()))
    r = simulate(cfg, fidelity=fidelity)
    if quantity == "unit_time_s":
        return r.units[unit].interval_ps * 1e-12
    return r.frame_time_s if quantity == "frame_time_s" else 1.0 / r.frame_time_s


def _observations(configs, truth, rng, rel, quantity="frame_time_s", fidelity="event"):
    out = []
    for overrides in configs:
        exact = _truth_value(overrides, truth, quantity, fidelity=fidelity)
        sigma = rel * exact
        out.append({"set": overrides, quantity: exact + sigma * float(rng.standard_normal()),
                    ("sigma_s" if quantity != "frames_per_s" else "sigma_frames_per_s"): sigma})
    return out


def _cal(tmp_path, data):
    return calibration_from_data(data, "test.yaml", tmp_path / "test.yaml")


# -- recovery ---------------------------------------------------------------------------------

TWO_TRUTH = {"rdp.ray_setup_ns": 57.3, "vcp.node_latency_ns": 83.1}
TWO_CONFIGS = [{**SMALL, "memory.cycle_ns": 30.0},                                  # VCP-bound
               {**SMALL, "memory.cycle_ns": 30.0, "vcp.node_pipeline_stages": 4},   # RDP-bound
               {**SMALL, "memory.cycle_ns": 30.0, "vcp.node_pipeline_stages": 4,
                "rdp.culling": False}]


@pytest.mark.parametrize("move", ["de", "stretch"])
def test_known_parameters_are_recovered_from_event_tier_data(tmp_path, move):
    rng = np.random.default_rng(11)
    data = {"parameters": {"rdp.ray_setup_ns": {"prior": "uniform", "low": 5, "high": 250},
                           "vcp.node_latency_ns": {"prior": "loguniform", "low": 5,
                                                   "high": 500}},
            "observations": _observations(TWO_CONFIGS, TWO_TRUTH, rng, 0.01),
            "walkers": 16, "steps": 2500 if move == "stretch" else 800, "seed": 4, "move": move}
    out = calibrate(_cal(tmp_path, data))
    assert out.converged, out.convergence.problems
    for key, truth in TWO_TRUTH.items():
        s = out.summary[key]
        assert abs(s["median"] - truth) < 2 * s["sd"], (key, s["median"], s["sd"])
        assert s["q05"] < s["median"] < s["q95"] and s["q025"] < s["q05"] and s["q95"] < s["q975"]
        assert s["q16"] < s["median"] < s["q84"]
        # 1 % timing noise pins a ~60-80 ns unit time to about a nanosecond
        assert s["sd"] < 2.0


def test_rates_and_unit_times_are_observables_too(tmp_path):
    truth = {"memory.cycle_ns": 123.0, "sp.pixel_ns": 41.0}
    rng = np.random.default_rng(2)
    obs = _observations([{**SMALL, "rdp.culling": False}], truth, rng, 0.01,
                        quantity="frames_per_s")
    exact = _truth_value(SMALL, truth, "unit_time_s", unit="sp")
    obs.append({"set": SMALL, "unit_time_s": exact * (1 + 0.02 * rng.standard_normal()),
                "unit": "sp", "sigma_rel": 0.02})
    data = {"parameters": {"memory.cycle_ns": {"prior": "normal", "mean": 100, "sd": 40},
                           "sp.pixel_ns": {"prior": "truncnormal", "mean": 50, "sd": 30,
                                           "low": 0}},
            "observations": obs, "walkers": 12, "steps": 800, "seed": 9}
    out = calibrate(_cal(tmp_path, data))
    assert out.converged, out.convergence.problems
    for key, value in truth.items():
        s = out.summary[key]
        assert abs(s["median"] - value) < 2 * s["sd"], (key, s)


# -- coverage against the exact posterior ------------------------------------------------------

def _linear(configs, key, a_value, b_value):
    """Each config's frame time as intercept + slope * value (exact for a PVM-bound machine)."""
    fa = np.array([_truth_value(c, {key: a_value}, fidelity="analytic") for c in configs])
    fb = np.array([_truth_value(c, {key: b_value}, fidelity="analytic") for c in configs])
    slope = (fb - fa) / (b_value - a_value)
    return fa - slope * a_value, slope


@pytest.mark.slow
def test_90_percent_intervals_cover_the_truth_about_90_percent_of_the_time(tmp_path):
    key, truth, datasets = "memory.cycle_ns", 120.0, 30
    configs = [{**SMALL, "rdp.culling": False}, {**SMALL, "screen.width": 24,
                                                 "screen.height": 24}]
    intercept, slope = _linear(configs, key, 100.0, 140.0)
    exact = intercept + slope * truth
    assert np.allclose(exact, [_truth_value(c, {key: truth}, fidelity="event") for c in configs],
                       rtol=1e-9)   # the event tier agrees with the line: the oracle is exact
    sigma = 0.01 * exact
    z90 = stats.norm.ppf(0.95)
    covered, widths, exact_widths = 0, [], []
    for k in range(datasets):
        rng = np.random.default_rng(1000 + k)
        y = exact + sigma * rng.standard_normal(len(configs))
        obs = [{"set": c, "frame_time_s": float(v), "sigma_s": float(s)}
               for c, v, s in zip(configs, y, sigma)]
        data = {"parameters": {key: {"prior": "uniform", "low": 20, "high": 300}},
                "observations": obs, "walkers": 8, "steps": 500, "burn": 100, "seed": k}
        out = calibrate(_cal(tmp_path, data))
        assert out.converged, out.convergence.problems
        s = out.summary[key]
        # The exact posterior (flat prior, linear model, Gaussian errors) is normal.
        precision = float(np.sum((slope / sigma) ** 2))
        mean = float(np.sum(slope * (y - intercept) / sigma ** 2) / precision)
        sd = 1 / math.sqrt(precision)
        # Each quantile within 4 Monte Carlo standard errors (from the run's effective
        # sample size) of the exact one: about 0.2 sd for the median, 0.35 sd for q05, q95.
        ess = s["ess"]
        se_median = math.sqrt(0.25 / ess) / stats.norm.pdf(0) * sd
        se_tail = math.sqrt(0.05 * 0.95 / ess) / stats.norm.pdf(z90) * sd
        assert s["median"] == pytest.approx(mean, abs=4 * se_median)
        assert s["q05"] == pytest.approx(mean - z90 * sd, abs=4 * se_tail)
        assert s["q95"] == pytest.approx(mean + z90 * sd, abs=4 * se_tail)
        covered += s["q05"] <= truth <= s["q95"]
        widths.append(s["q95"] - s["q05"])
        exact_widths.append(2 * z90 * sd)
    # Binomial(30, 0.9): fewer covered than its 0.1 % quantile would mean broken intervals.
    assert covered >= stats.binom.ppf(0.001, datasets, 0.9), covered
    # and intervals too wide would cover too often: their width is the exact one.
    assert np.mean(widths) == pytest.approx(np.mean(exact_widths), rel=0.05)


# -- the command: refusal, determinism, outputs -----------------------------------------------

@pytest.fixture
def calibration_file(models_dir):
    """``calibration_file(folder, steps=500, seed=3, name="c.yaml", **extra)``: write a small
    one-parameter calibration (memory.cycle_ns from event-tier data, one prediction) that
    converges in 500 steps; ``extra`` keys are added to the file.  Its path."""
    def write(folder, steps=500, seed=3, name="c.yaml", **extra):
        rng = np.random.default_rng(5)
        configs = [{**SMALL, "rdp.culling": False}]
        data = {"schema_version": 1, "model": str(models_dir / "akashi92.yaml"),
                "parameters": {"memory.cycle_ns": {"prior": "loguniform", "low": 20,
                                                   "high": 400}},
                "observations": _observations(configs, {"memory.cycle_ns": 120.0}, rng, 0.01),
                "walkers": 8, "steps": steps, "seed": seed,
                "predict": {"points": [{"set": {**SMALL}, "label": "std", "published": 7e-5}]}}
        data.update(extra)
        path = folder / name
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path
    return write


def test_a_chain_that_has_not_converged_is_refused(tmp_path, capsys, calibration_file):
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text("{}")   # a stale summary of an earlier run
    code = main(["calibrate", str(calibration_file(tmp_path, steps=40, burn=10)), "--out",
                 str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 3
    assert "has not converged" in err and "raise steps to at least" in err
    assert not (out / "summary.json").exists() and not (out / "corner.png").exists()
    diag = json.loads((out / "diagnostics.json").read_text())
    assert diag["converged"] is False and diag["problems"]
    assert (out / "chain.npz").exists()   # kept for inspection


def test_the_same_seed_gives_the_same_chain(tmp_path, capsys, calibration_file):
    path = calibration_file(tmp_path)
    for name in ("a", "b"):
        assert main(["calibrate", str(path), "--out", str(tmp_path / name), "--quiet"]) == 0
    for f in ("chain.npz", "summary.json", "predictive.json", "corner.png", "trace.png"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
    other = calibration_file(tmp_path, seed=4, name="d.yaml")
    assert main(["calibrate", str(other), "--out", str(tmp_path / "c"), "--quiet"]) == 0
    with np.load(tmp_path / "a" / "chain.npz") as a, np.load(tmp_path / "c" / "chain.npz") as c:
        assert not np.array_equal(a["chain"], c["chain"])
        assert int(a["seed"]) == 3 and int(c["seed"]) == 4
        assert json.loads(str(a["config_json"]))["calibration"]["seed"] == 3


def test_json_gives_the_posterior_summary(tmp_path, capsys, calibration_file):
    out = tmp_path / "out"
    code = main(["calibrate", str(calibration_file(tmp_path)), "--out", str(out), "--quiet",
                 "--json"])
    lines = capsys.readouterr().out.strip().splitlines()
    assert code == 0 and len(lines) == 1              # one object, on one line
    j = json.loads(lines[0])
    assert j["converged"] is True
    assert j["parameters"] == json.loads((out / "summary.json").read_text())


def test_outputs_of_a_converged_run(tmp_path, capsys, calibration_file):
    out = tmp_path / "out"
    code = main(["calibrate", str(calibration_file(tmp_path)), "--out", str(out), "--quiet"])
    stdout = capsys.readouterr().out
    assert code == 0
    assert "memory.cycle_ns" in stdout and "90 % interval" in stdout
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary) == ["memory.cycle_ns"]
    s = summary["memory.cycle_ns"]
    for q in ("median", "q05", "q95", "q16", "q84", "q025", "q975"):
        assert isinstance(s[q], float)
    assert s["q025"] < s["q05"] < s["q16"] < s["median"] < s["q84"] < s["q95"] < s["q975"]
    with np.load(out / "chain.npz") as z:
        assert z["chain"].shape == (500, 8, 1) and z["log_prob"].shape == (500, 8)
        assert np.allclose(np.quantile(z["chain"][int(z["burn"]):, :, 0], 0.5), s["median"])
    pred = json.loads((out / "predictive.json").read_text())
    point = pred["predict"]["points"][0]
    assert point["label"] == "std" and point["published"] == 7e-5
    assert point["q05"] < point["median"] < point["q95"]
    assert isinstance(point["published_in_90"], bool)
    assert pred["observations"][0]["z"] == pytest.approx(0.0, abs=3.0)
    md = (out / "summary.md").read_text()
    assert "| `memory.cycle_ns` | loguniform(20, 400) |" in md and "68 % interval" in md
    for png in ("corner.png", "trace.png", "predictive.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    run = json.loads((out / "run.json").read_text())
    assert run["seed"] == 3 and run["converged"] is True and run["wall_s"] > 0


def test_log_probabilities_go_through_the_injected_map(tmp_path, calibration_file):
    text = calibration_file(tmp_path, steps=200).read_text()
    cal = calibration_from_data(yaml.safe_load(text),
                                "c.yaml", tmp_path / "c.yaml")
    calls = []

    def recording_map(fn, items):
        items = list(items)
        calls.append(len(items))
        return [fn(x) for x in reversed(items)][::-1]   # evaluation order must not matter

    a = calibrate(cal, map_fn=recording_map)
    b = calibrate(cal)
    # two half-ensembles of 4 walkers per step (quarters of 2 for the snooker move)
    sampling = calls[-2 * 200:]
    assert set(sampling) <= {2, 4} and 4 in sampling
    assert np.array_equal(a.chain.chain_u, b.chain.chain_u)


@pytest.mark.slow
def test_worker_processes_give_the_same_chain(tmp_path, calibration_file):
    from dse.calibrate.executor import executor_map
    text = calibration_file(tmp_path, steps=30).read_text()
    cal = calibration_from_data(yaml.safe_load(text),
                                "c.yaml", tmp_path / "c.yaml")
    with executor_map(jobs=2) as map_fn:
        a = calibrate(cal, map_fn=map_fn)
    assert np.array_equal(a.chain.chain_u, calibrate(cal).chain.chain_u)


@pytest.mark.slow
def test_peers_example_recovers_the_pipeline_clock_and_predicts_the_third_figure(
        tmp_path, root_dir):
    from dse.config.calibration import load_calibration
    out = calibrate(load_calibration(root_dir / "sweeps" / "calibrate" /
                                     "peers-pipeline-scaling.yaml"))
    assert out.converged, out.convergence.problems
    s = out.summary["memory.cycle_ns"]
    clock_ns = 1e9 / (30 * 256 * 256 * 64)    # 30 frames of 256^2 rays x 64 clocks per second
    assert s["q05"] < clock_ns < s["q95"]
    third = out.predictions[0]
    assert third["label"].startswith("1024^3") and third["published_in_90"]
