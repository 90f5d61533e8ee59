"""Every tier against the event model on randomised configurations (property-based).

The vector tier must give the event model's times to the picosecond wherever
service times are deterministic, which in this model is everywhere: FIFOs and
blocking, pipelined stages, refresh, the bursty RDP, SP filters, reloads and
multi-frame runs included.  The analytic tier must equal it whenever it says
it is exact.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from dse.api import run_tier
from dse.config import load_machine
from dse.machine import machine_timing, stream_from_positions
from dse.tiers.event import simulate_event
from dse.machine.raycost import for_stream
from dse.tiers.analytic import analytic_exact, simulate_analytic
from dse.tiers.vector import simulate_vector

machines = st.fixed_dictionaries({
    "memory.cycle_ns": st.sampled_from([10, 25, 50, 100, 150, 333.3]),
    "vcp.node_latency_ns": st.sampled_from([20, 80, 150, 250]),
    "vcp.node_pipeline_stages": st.integers(1, 4),
    "vcp.arity": st.sampled_from([2, 4]),
    "volume.n": st.sampled_from([1, 7, 64, 100]),
    "vmu.interpolation": st.sampled_from(["discrete", "continuous"]),
    "lut.latency_ns": st.sampled_from([0, 35, 120]),
    "lut.pipeline_stages": st.integers(1, 3),
    "sp.pixel_ns": st.sampled_from([0, 50, 130, 300]),
    "rdp.ray_setup_ns": st.sampled_from([0, 50, 170]),
    "rdp.pixel_test_ns": st.sampled_from([0, 5, 30, 90]),
    "rdp.cull_mode": st.sampled_from(["pixels", "spans"]),
    "rdp.span_setup_ns": st.sampled_from([0, 20, 100, 400]),
    "fifo.rdp_pvm": st.integers(1, 5),
    "fifo.pvm_lut": st.integers(1, 5),
    "fifo.lut_vcp": st.integers(1, 5),
    "fifo.vcp_sp": st.integers(1, 5),
    "run.frames": st.sampled_from([1, 1, 2, 3]),
    "sp.frame_filter_ns": st.sampled_from([0, 0, 500, 5000, 50000]),
    "sp.double_buffer": st.booleans(),
    "host.load_volume": st.booleans(),
    "host.reload_per_frame": st.booleans(),
    "host.overlap": st.booleans(),
    "host.broadcast": st.booleans(),
    "host.link_mb_per_s": st.sampled_from([1e3, 1e5, 1e7]),
})
refresh = st.one_of(st.none(), st.tuples(st.sampled_from([50, 200, 1000]),
                                         st.sampled_from([1, 1.5, 3, 20, 100])))


def stream_from_mask(bits, row=7):
    """The stream of a 1-D mask, read as rows of ``row`` pixels: a span set-up at every
    row's first pixel (the timing charges them only with cull_mode spans)."""
    bits = np.asarray(bits, dtype=bool)
    return stream_from_positions(np.flatnonzero(bits), bits.size,
                                 span_starts=np.arange(0, bits.size, row))


def _config(over, ref):
    over = dict(over)
    if ref is not None:
        r, factor = ref
        over["memory.refresh_ns"] = r
        over["memory.refresh_interval_ns"] = r + over["memory.cycle_ns"] * factor
    return load_machine(None, list(over.items()))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(over=machines, ref=refresh, bits=st.lists(st.booleans(), min_size=1, max_size=300),
       phase=st.floats(0, 0.999))
def test_vector_tier_equals_the_event_model_to_the_picosecond(over, ref, bits, phase):
    timing = machine_timing(_config(over, ref))
    if timing.refresh_on:
        timing = dataclasses.replace(
            timing, refresh_phase_ps=int(phase * timing.refresh_interval_ps))
    stream = stream_from_mask(np.array(bits))
    ev, vec = simulate_event(timing, stream), simulate_vector(timing, stream)
    assert vec.frame_time_ps == ev.frame_time_ps
    assert vec.frame_ends_ps == ev.frame_ends_ps
    assert vec.units == ev.units
    assert vec.latency_ps == ev.latency_ps
    assert vec.ray_latency_max_ps == ev.ray_latency_max_ps
    assert vec.ray_latency_mean_ps == pytest.approx(ev.ray_latency_mean_ps, rel=1e-12)
    assert vec.initiation_interval_ps == pytest.approx(ev.initiation_interval_ps, rel=1e-12)
    for name, occ in ev.fifo_mean_occupancy.items():
        assert vec.fifo_mean_occupancy[name] == pytest.approx(occ, rel=1e-12, abs=1e-15)
        # A ray taken at the instant another enters: the event model may still count it.
        assert 0 <= ev.fifo_max_occupancy[name] - vec.fifo_max_occupancy[name] <= 1
    assert vec.extra.get("refresh_stall_s") == ev.extra.get("refresh_stall_s")


@settings(max_examples=120, deadline=None)
@given(over=machines, ref=refresh, bits=st.lists(st.booleans(), min_size=1, max_size=200))
def test_analytic_tier_equals_the_event_model_whenever_it_claims_to_be_exact(over, ref, bits):
    timing = machine_timing(_config(over, ref))
    stream = stream_from_mask(np.array(bits))
    exact, why = analytic_exact(for_stream(timing, stream), stream.pixels, stream.dispatched)
    an = simulate_analytic(timing, stream)
    ev = simulate_event(timing, stream)
    if exact:
        assert an.frame_time_ps == ev.frame_time_ps, why
        assert an.error_bound_ps == 0.0
    else:
        assert an.error_bound_ps is None and an.why.startswith("approximate")


@settings(max_examples=60, deadline=None)
@given(over=machines, ref=refresh, bits=st.lists(st.booleans(), min_size=1, max_size=120))
def test_auto_runs_an_exact_tier_and_says_which(over, ref, bits):
    timing = machine_timing(_config(over, ref))
    stream = stream_from_mask(np.array(bits))
    auto = run_tier("auto", timing, stream)
    assert auto.fidelity in ("analytic", "vector")
    assert auto.why.startswith(f"auto: {auto.fidelity}")
    assert auto.frame_time_ps == simulate_event(timing, stream).frame_time_ps
    assert auto.to_json()["error_bound_s"] == 0.0


@settings(max_examples=40, deadline=None)
@given(over=machines, bits=st.lists(st.booleans(), min_size=2, max_size=200))
def test_bursty_rdp_alone_keeps_the_closed_form_a_lower_bound(over, bits):
    # One frame, no refresh: every ray costs at least what the closed form charges.
    over = {**over, "run.frames": 1}
    timing = machine_timing(_config(over, None))
    stream = stream_from_mask(np.array(bits))
    assert simulate_analytic(timing, stream).frame_time_ps <= \
        simulate_event(timing, stream).frame_time_ps
