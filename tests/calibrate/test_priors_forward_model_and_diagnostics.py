"""The pieces of a calibration: priors, forward model, likelihood, diagnostics, chain files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, stats

from dse.api import simulate
from dse.tiers import FIDELITIES
from dse.calibrate.diagnostics import autocorr_times, check_convergence
from dse.calibrate.forward import Forward
from dse.calibrate.priors import Prior
from dse.calibrate.problem import build_problem
from dse.config.calibration import calibration_from_data
from dse.config.load import load_scene, machine_from_dict
from dse.io.calibration_out import npz_bytes

PRIORS = [Prior("uniform", low=10.0, high=200.0), Prior("loguniform", low=2.0, high=500.0),
          Prior("normal", mean=50.0, sd=7.0),
          Prior("truncnormal", mean=20.0, sd=30.0, low=0.0, high=None),
          Prior("truncnormal", mean=5.0, sd=1.0, low=9.0, high=12.0)]


@pytest.mark.parametrize("prior", PRIORS, ids=lambda p: p.describe())
def test_prior_density_integrates_to_one_and_matches_its_draws(prior):
    lo, hi = prior.bounds_u
    lo = max(lo, (prior.mean or 0) - 12 * (prior.sd or 1)) if math.isinf(lo) else lo
    hi = min(hi, (prior.mean or 0) + 12 * (prior.sd or 1)) if math.isinf(hi) else hi
    mass, _ = integrate.quad(lambda u: math.exp(prior.logpdf_u(u)), lo, hi, limit=200)
    assert mass == pytest.approx(1.0, abs=1e-6)
    draws = prior.sample_u(np.random.default_rng(3), 4000)
    assert np.all((draws >= prior.bounds_u[0]) & (draws <= prior.bounds_u[1]))
    cdf = np.vectorize(lambda u: integrate.quad(lambda t: math.exp(prior.logpdf_u(t)), lo,
                                                max(lo, min(u, hi)))[0])
    grid = np.quantile(draws, np.linspace(0.05, 0.95, 7))
    # The empirical CDF of 4000 draws is within ~4 standard errors of the density's CDF.
    assert np.max(np.abs(cdf(grid) - np.linspace(0.05, 0.95, 7))) < 4 * 0.5 / math.sqrt(4000)


def test_loguniform_is_flat_in_log_and_one_over_x_in_x():
    p = Prior("loguniform", low=1.0, high=1000.0)
    assert p.logpdf_u(math.log(2.0)) == p.logpdf_u(math.log(900.0))
    assert p.median == pytest.approx(math.sqrt(1000.0))
    # density in x = density in u / x
    x = 7.0
    assert math.exp(p.logpdf_u(math.log(x))) / x == pytest.approx(
        stats.loguniform.pdf(x, 1.0, 1000.0))
    assert p.logpdf_u(math.log(0.5)) == -math.inf


@pytest.fixture
def calibration(models_dir, scenes_dir):
    """``calibration(folder, **extra)``: a loaded calibration of two parameters (an RDP and a
    VCP time) with four observations of every kind (a frame time, a rate, a scene file's
    frame time, a unit's time), ``extra`` keys added."""
    def load(folder, **extra):
        data = {"model": str(models_dir / "akashi92.yaml"),
                "parameters": {"rdp.ray_setup_ns": {"prior": "uniform", "low": 10, "high": 200},
                               "vcp.node_latency_ns": {"prior": "loguniform", "low": 10,
                                                       "high": 400}},
                "observations": [
                    {"set": {"volume.n": 64, "screen.width": 40, "screen.height": 30,
                             "memory.cycle_ns": 30}, "frame_time_s": 1e-4, "sigma_rel": 0.01},
                    {"set": {"volume.n": 256, "screen.width": 48, "screen.height": 48,
                             "rdp.culling": False}, "frames_per_s": 900.0, "sigma_rel": 0.02},
                    {"set": {"screen.width": 64, "screen.height": 64}, "scene": str(
                        scenes_dir / "close-oblique.yaml"), "frame_time_s": 2e-4,
                     "sigma_s": 1e-6},
                    {"set": {"volume.n": 64}, "unit_time_s": 8e-8, "unit": "vcp",
                     "sigma_s": 2e-9}],
                "walkers": 8, "steps": 100, "seed": 1}
        data.update(extra)
        return calibration_from_data(data, "test.yaml", folder / "test.yaml")
    return load


def test_fast_analytic_path_equals_the_api(tmp_path, calibration, scenes_dir):
    problem = build_problem(calibration(tmp_path))
    rng = np.random.default_rng(5)
    scene = load_scene(scenes_dir / "close-oblique.yaml")
    cal = problem.cal
    for _ in range(5):
        values = [float(rng.uniform(10, 200)), float(rng.uniform(10, 400))]
        for obs, ocfg in zip(problem.likelihood.observations, cal.cfg.observations):
            cfg = machine_from_dict(cal.model_data, cal.model_source,
                                    list(ocfg.set_.items()) + list(zip(problem.keys, values)))
            # the fast machine is the fully validated one
            assert problem.forward.configure(obs.point.config, values) == cfg
            res = simulate(cfg, scene if ocfg.scene else None, fidelity="analytic")
            want = {"frame_time_s": res.frame_time_s, "frames_per_s": 1 / res.frame_time_s,
                    "unit_time_s": res.units.get(ocfg.unit or "vcp").interval_ps * 1e-12}
            got = problem.forward.predict(obs.point, values)
            assert got == pytest.approx(want[ocfg.quantity], rel=1e-12)


@pytest.mark.parametrize("fidelity", [f for f in FIDELITIES if f != "analytic"])
def test_every_other_tier_gives_what_the_api_gives(tmp_path, fidelity, calibration, scenes_dir):
    problem = build_problem(calibration(tmp_path))
    forward = Forward(problem.keys, fidelity)
    values = [77.0, 91.0]
    scene = load_scene(scenes_dir / "close-oblique.yaml")
    for obs, ocfg in zip(problem.likelihood.observations[:3], problem.cal.cfg.observations):
        cfg = forward.configure(obs.point.config, values)
        res = simulate(cfg, scene if ocfg.scene else None, fidelity=fidelity)
        want = res.frame_time_s if ocfg.quantity == "frame_time_s" else 1 / res.frame_time_s
        assert forward.predict(obs.point, values) == pytest.approx(want, rel=1e-12)


def test_a_parameter_that_changes_the_ray_stream_is_timed_on_its_own_stream(tmp_path,
                                                                          models_dir):
    # Page-mode DRAM: the stream carries each ray's row misses at memory.cycle_ns, so a
    # stream built at one cycle time must not time another.
    data = {"model": str(models_dir / "akashi92-dram.yaml"),
            "parameters": {"memory.cycle_ns": {"prior": "uniform", "low": 60, "high": 300}},
            "observations": [{"set": {"volume.n": 64, "screen.width": 40, "screen.height": 30},
                              "frame_time_s": 1e-4, "sigma_rel": 0.01}],
            "fidelity": "vector", "walkers": 4, "steps": 100, "seed": 1}
    problem = build_problem(calibration_from_data(data, "test.yaml", tmp_path / "test.yaml"),
                            evaluate=False)
    point = problem.likelihood.observations[0].point
    got = [problem.forward.predict(point, [c]) for c in (80.0, 250.0)]
    want = [simulate(problem.forward.configure(point.config, [c]), fidelity="vector")
            .frame_time_s for c in (80.0, 250.0)]
    assert got == pytest.approx(want, rel=1e-12) and got[0] != got[1]


def test_a_value_the_schema_refuses_has_zero_likelihood(tmp_path, calibration):
    problem = build_problem(calibration(tmp_path))
    assert problem.likelihood([-3.0, 50.0]) == -math.inf     # ray_setup_ns must be >= 0
    assert problem.posterior(np.array([-3.0, math.log(50.0)])) == -math.inf
    assert math.isfinite(problem.likelihood([50.0, 50.0]))


def test_gaussian_likelihood_is_the_textbook_formula(tmp_path, calibration):
    problem = build_problem(calibration(tmp_path))
    values = [60.0, 70.0]
    f = np.array(problem.likelihood.predictions(values))
    y = np.array([o.value for o in problem.likelihood.observations])
    s = np.array([o.sigma for o in problem.likelihood.observations])
    assert s[0] == pytest.approx(1e-6) and s[1] == pytest.approx(18.0)   # sigma_rel x value
    want = float(np.sum(stats.norm.logpdf(y, loc=f, scale=s)))
    assert problem.likelihood(values) == pytest.approx(want, rel=1e-12)
    u = np.array([60.0, math.log(70.0)])
    lp = -math.log(190.0) - math.log(math.log(40.0))
    assert problem.posterior(u) == pytest.approx(want + lp, rel=1e-12)


def test_points_on_one_machine_share_one_object(tmp_path, calibration):
    obs = [{"set": {"volume.n": 64}, "unit_time_s": 5e-8, "unit": u, "sigma_rel": 0.02}
           for u in ("rdp", "vcp")]
    problem = build_problem(calibration(tmp_path, observations=obs))
    a, b = (o.point for o in problem.likelihood.observations)
    assert a.config is b.config


def test_insensitive_parameters_are_named(tmp_path, calibration):
    obs = [{"set": {"volume.n": 64}, "unit_time_s": 5e-8, "unit": "rdp", "sigma_rel": 0.02}]
    problem = build_problem(calibration(tmp_path, observations=obs))
    assert problem.insensitive == ("vcp.node_latency_ns",)


def _ar1(steps, walkers, phi, rng):
    x = np.zeros((steps, walkers))
    e = rng.standard_normal((steps, walkers)) * math.sqrt(1 - phi * phi)
    for t in range(1, steps):
        x[t] = phi * x[t - 1] + e[t]
    return x[:, :, None]


def test_autocorrelation_time_of_an_ar1_chain():
    # AR(1) with coefficient phi has tau = (1 + phi) / (1 - phi) = 9 for phi = 0.8.
    chain = _ar1(20000, 8, 0.8, np.random.default_rng(0))
    assert autocorr_times(chain)[0] == pytest.approx(9.0, rel=0.15)


def test_convergence_rules_and_their_advice():
    rng = np.random.default_rng(1)
    good = check_convergence(_ar1(3000, 8, 0.8, rng), np.full(8, 0.4), 500, ["a"])
    assert good.converged and not good.problems
    short = check_convergence(_ar1(300, 8, 0.8, rng), np.full(8, 0.4), 50, ["a"])
    assert not short.converged
    assert "raise steps to at least" in short.problems[0]
    low = check_convergence(_ar1(3000, 8, 0.8, rng), np.full(8, 0.02), 500, ["a"])
    assert any("below 0.1" in p for p in low.problems)
    high = check_convergence(_ar1(3000, 8, 0.8, rng), np.full(8, 0.97), 500, ["a"])
    assert any("above 0.9" in p for p in high.problems)
    stuck = check_convergence(np.ones((3000, 8, 1)), np.zeros(8), 500, ["a"])
    assert any("cannot be estimated" in p for p in stuck.problems)
    burn = check_convergence(_ar1(3000, 8, 0.8, rng), np.full(8, 0.4), 5, ["a"])
    assert any("raise burn" in p for p in burn.problems)


def test_chain_archive_bytes_depend_on_the_arrays_only(tmp_path):
    arrays = {"chain": np.arange(24.0).reshape(2, 3, 4), "seed": np.int64(7),
              "parameters": np.array(["a.b_ns", "c.d_ns"])}
    one, two = npz_bytes(arrays), npz_bytes(dict(reversed(list(arrays.items()))))
    assert one == two
    (tmp_path / "c.npz").write_bytes(one)
    with np.load(tmp_path / "c.npz") as z:
        assert np.array_equal(z["chain"], arrays["chain"]) and int(z["seed"]) == 7
        assert list(z["parameters"]) == ["a.b_ns", "c.d_ns"]
