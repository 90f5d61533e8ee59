"""The sampled tier: its 99 % interval covers the event model on a seeded benchmark set.

The reference for the coverage set is the vector tier, which equals the event
model to the picosecond (tests/tiers/test_agreement.py); a few points are also
checked against the event model itself.
"""

from __future__ import annotations

import numpy as np
import pytest

from dse.api import ray_stream, resolve_geometry, simulate
from dse.config import load_machine
from dse.machine import machine_timing, stream_from_mask
from dse.tiers.event import simulate_event
from dse.tiers.sampled import simulate_sampled
from dse.tiers.vector import simulate_vector


def _benchmark_set(seed: int, n: int):
    """n random design points on the paper's 512 x 512 standard view."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        over = {
            "memory.cycle_ns": float(rng.choice([25, 50, 100, 150])),
            "vcp.node_latency_ns": float(rng.choice([40, 80, 120, 200])),
            "vcp.node_pipeline_stages": int(rng.integers(1, 3)),
            "lut.latency_ns": float(rng.choice([35, 120])),
            "sp.pixel_ns": float(rng.choice([50, 90, 140])),
            "rdp.ray_setup_ns": float(rng.choice([20, 50, 90])),
            "rdp.pixel_test_ns": float(rng.choice([0, 5, 20, 40])),
            "rdp.cull_mode": str(rng.choice(["pixels", "spans"])),
            "fifo.rdp_pvm": int(rng.choice([1, 2, 4, 8])),
            "fifo.pvm_lut": int(rng.choice([1, 4])),
            "fifo.lut_vcp": int(rng.choice([1, 4])),
            "fifo.vcp_sp": int(rng.choice([1, 4])),
        }
        if rng.random() < 0.4:
            over["memory.refresh_ns"] = float(rng.choice([100, 200, 400]))
            over["memory.refresh_interval_ns"] = float(rng.choice([4000, 15600]))
        if rng.random() < 0.3:
            over["run.frames"] = 2
            over["sp.frame_filter_ns"] = float(rng.choice([0, 1e5, 2e6]))
        yield over


@pytest.fixture(scope="module")
def standard_stream():
    cfg = load_machine(None, [])
    return ray_stream(cfg, resolve_geometry(cfg, None))


@pytest.mark.slow
def test_sampled_interval_covers_the_exact_frame_on_a_seeded_benchmark_set(standard_stream):
    points = list(_benchmark_set(seed=2024, n=40))
    covered, halves = 0, []
    for i, over in enumerate(points):
        timing = machine_timing(load_machine(None, list(over.items())))
        exact = simulate_vector(timing, standard_stream).frame_time_ps
        r = simulate_sampled(timing, standard_stream, np.random.default_rng(i))
        lo, hi = r.ci_ps
        covered += lo <= exact <= hi
        halves.append((hi - lo) / 2 / exact)
        assert r.extra["rays_simulated"] < 0.1 * standard_stream.dispatched * timing.frames
    assert covered >= 0.99 * len(points)          # i.e. all 40
    assert max(halves) <= 0.01


def test_sampled_interval_covers_the_event_model_itself(standard_stream):
    for i, over in enumerate([{}, {"rdp.pixel_test_ns": 40, "fifo.rdp_pvm": 1,
                                   "rdp.cull_mode": "pixels"},
                              {"memory.refresh_ns": 200, "memory.refresh_interval_ns": 4000,
                               "memory.cycle_ns": 50, "vcp.node_latency_ns": 120}]):
        timing = machine_timing(load_machine(None, list(over.items())))
        ev = simulate_event(timing, standard_stream).frame_time_ps
        r = simulate_sampled(timing, standard_stream, np.random.default_rng(i))
        assert r.ci_ps[0] <= ev <= r.ci_ps[1], over
        assert r.fidelity == "sampled" and r.to_json()["ci_s"][0] <= r.frame_time_s


def test_same_seed_gives_the_same_estimate(standard_stream):
    timing = machine_timing(load_machine(None, [("rdp.pixel_test_ns", 30),
                                                ("rdp.cull_mode", "pixels"),
                                                ("memory.refresh_ns", 200),
                                                ("memory.refresh_interval_ns", 4000)]))
    a = simulate_sampled(timing, standard_stream, np.random.default_rng(7))
    b = simulate_sampled(timing, standard_stream, np.random.default_rng(7))
    assert (a.frame_time_ps, a.ci_ps) == (b.frame_time_ps, b.ci_ps)


def test_a_stream_too_short_to_sample_is_simulated_whole():
    cfg = load_machine(None, [("screen.width", 32), ("screen.height", 32),
                              ("rdp.pixel_test_ns", 30), ("rdp.cull_mode", "pixels")])
    r = simulate(cfg, fidelity="sampled")
    ev = simulate(cfg, fidelity="event")
    assert r.fidelity == "sampled" and r.frame_time_ps == ev.frame_time_ps
    assert r.ci_ps == (ev.frame_time_ps, ev.frame_time_ps)
    assert "too short" in r.why


def test_sampled_interval_has_a_floor_even_when_every_draw_agrees(standard_stream):
    timing = machine_timing(load_machine(None, []))
    r = simulate_sampled(timing, standard_stream, np.random.default_rng(0))
    lo, hi = r.ci_ps
    assert hi - lo == pytest.approx(2e-3 * r.frame_time_ps, rel=1e-6)


def test_empty_stream_gives_the_rdp_scan_time():
    timing = machine_timing(load_machine(None, [("rdp.pixel_test_ns", 10),
                                                ("rdp.cull_mode", "pixels")]))
    r = simulate_sampled(timing, stream_from_mask(np.zeros(50, bool)), np.random.default_rng(0))
    assert r.frame_time_ps == 50 * 10_000


def test_a_sampled_result_names_its_closed_form_fields(standard_stream):
    from dse.tiers.sampled import CLOSED_FORM_FIELDS
    timing = machine_timing(load_machine(None, []))
    j = simulate_sampled(timing, standard_stream, np.random.default_rng(0)).to_json()
    assert j["closed_form_fields"] == list(CLOSED_FORM_FIELDS)
    assert "closed form, not from the sample: bottleneck" in j["why"]
    for name in CLOSED_FORM_FIELDS:
        assert name.split(".")[0] in j
    # A stream simulated whole has every field from the event model: none is named.
    short = simulate_sampled(timing, stream_from_mask(np.ones(40, bool)),
                             np.random.default_rng(0)).to_json()
    assert "closed_form_fields" not in short
