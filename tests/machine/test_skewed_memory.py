"""The skewed memory: bank conflicts counted per ray, and what they do to the frame."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

from dse.api import ray_stream, resolve_geometry, run_tier, simulate
from dse.config import load_machine, load_scene
from dse.errors import InputError
from dse.geometry import setup_rays
from dse.machine import machine_timing
from dse.tiers.event import simulate_event
from dse.machine.skew import beam_cycles, module_of, setup_cycles, skewed_ray_cycles
from dse.tiers.analytic import simulate_analytic
from dse.tiers.vector import simulate_vector


def _slow_cycles(setup, dims, n, modules, continuous, split):
    """Brute force in plain Python: the oracle for the compiled counter."""
    out = []
    ax_bc = {0: (1, 2), 1: (0, 2), 2: (0, 1)}
    for r in range(len(setup)):
        a = int(setup.axis[r])
        b_ax, c_ax = ax_bc[a]
        nb, nc, na = dims[b_ax], dims[c_ax], dims[a]
        o_a, d_a = setup.origin[r, a], setup.direction[r, a]
        per = Counter()
        for i in range(min(n, na)):
            if (i - o_a) / d_a <= 0:
                continue                       # behind the eye: not sampled
            y = setup.entry[r, 0] + i * setup.step[r, 0]
            z = setup.entry[r, 1] + i * setup.step[r, 1]
            if not continuous:
                voxels = [(math.floor(y + 0.5), math.floor(z + 0.5))]
            else:
                fy, fz = math.floor(y), math.floor(z)
                voxels = [(fy + p, fz + q) for p in (0, 1) for q in (0, 1)]
            here = Counter()
            for vb, vc in voxels:
                if 0 <= vb < nb and 0 <= vc < nc:
                    here[(i + vb + vc) % modules] += 1
            for m, k in here.items():
                per[m] += 1 if split else k
        out.append(max(per.values(), default=0) or 1)
    return np.array(out)


def _scene_setup(scenes_dir, name, n, w=24, h=24):
    cfg = load_machine(None, [("volume.n", n), ("screen.width", w), ("screen.height", h)])
    geom = resolve_geometry(cfg, load_scene(scenes_dir / name), base_dir=scenes_dir)
    return cfg, geom, setup_rays(geom.camera, w, h, geom.dims, True)


@pytest.mark.parametrize("continuous,split", [(False, False), (True, False), (True, True)])
def test_compiled_counter_equals_brute_force_on_oblique_rays(continuous, split, scenes_dir):
    cfg, geom, s = _scene_setup(scenes_dir, "sphere.yaml", 64)
    got = setup_cycles(s, geom.dims, 64, 64, "continuous" if continuous else "discrete",
                       split)
    assert len(s) > 100
    assert np.array_equal(got, _slow_cycles(s, geom.dims, 64, 64, continuous, split))


def test_fewer_modules_than_planes_counts_residues_mod_nodes(scenes_dir):
    cfg, geom, s = _scene_setup(scenes_dir, "sphere.yaml", 64)
    got = setup_cycles(s, geom.dims, 64, 7, "discrete", False)
    assert np.array_equal(got, _slow_cycles(s, geom.dims, 64, 7, False, False))


def test_axis_parallel_rays_are_conflict_free(make_machine, scenes_dir):
    # Parallel view straight along +x: every ray reads the 512 voxels of one row.
    cfg = make_machine(memory__organisation="skewed", memory__copies=1, screen__width=64,
                  screen__height=64)
    geom = resolve_geometry(cfg, load_scene(scenes_dir / "parallel-axis-512.yaml"))
    stream = ray_stream(cfg, geom)
    assert stream.dispatched == 64 * 64
    assert set(stream.pvm_cycles.tolist()) == {1}


def test_oblique_perspective_rays_conflict(make_machine):
    cfg = make_machine(memory__organisation="skewed", memory__copies=1, screen__width=64,
                  screen__height=64)
    stream = ray_stream(cfg, resolve_geometry(cfg, None))      # the standard oblique view
    c = stream.pvm_cycles
    assert c.min() >= 1 and c.max() > 1 and c.mean() > 2


def test_module_formula_spreads_every_axis_beam():
    n = 16
    i = np.arange(n)
    for y, z in [(0, 0), (3, 11), (15, 15)]:
        for beam in (module_of(i, y, z, n), module_of(y, i, z, n), module_of(y, z, i, n)):
            assert sorted(beam.tolist()) == list(range(n))


@pytest.mark.parametrize("extent,modules", [(128, 4), (130, 4), (64, 64), (10, 64), (512, 32)])
def test_beam_closed_form_equals_the_counter(extent, modules):
    nb = 5
    bb, cc = np.meshgrid(np.arange(nb, dtype=float), np.arange(3, dtype=float))
    entry = np.stack([bb.ravel(), cc.ravel()], 1)
    k = entry.shape[0]
    got = skewed_ray_cycles(np.zeros(k, int), np.ones(k, int), np.zeros(k), entry,
                            np.zeros((k, 2)), (extent, nb, 3), extent, modules, "discrete",
                            False, front_only=False)
    assert set(got.tolist()) == {beam_cycles(extent, modules)} == {-(-extent // modules)}


def test_a_ray_that_reads_nothing_still_takes_one_cycle(make_machine, scenes_dir):
    # Culling off: rays that miss the volume read no voxel.
    cfg = make_machine(volume__n=64, screen__width=16, screen__height=16, rdp__culling=False,
                  memory__organisation="skewed", memory__copies=1)
    geom = resolve_geometry(cfg, load_scene(scenes_dir / "sphere.yaml"), base_dir=scenes_dir)
    s = setup_rays(geom.camera, 16, 16, geom.dims, False)
    missing = ~((s.t_far > 0) & (s.t_far >= np.maximum(s.t_near, 0)))
    assert missing.any()
    cyc = setup_cycles(s, geom.dims, 64, 64, "discrete", False)
    assert set(cyc[missing].tolist()) == {1}


def test_skewed_memory_costs_a_third_of_the_bytes_and_more_time(make_machine):
    tri = simulate(make_machine(volume__n=64, screen__width=48, screen__height=48),
                   fidelity="vector")
    sk = simulate(make_machine(volume__n=64, screen__width=48, screen__height=48,
                          memory__organisation="skewed", memory__copies=1), fidelity="vector")
    assert tri.memory_bytes == 3 * 64 ** 3 and sk.memory_bytes == 64 ** 3
    assert sk.frame_time_ps > tri.frame_time_ps
    assert sk.cost["shifter_ports"] == 64 and tri.cost["shifter_ports"] == 0
    assert sk.to_json()["memory_bytes"] == 64 ** 3


def test_every_tier_handles_per_ray_costs(make_machine):
    cfg = make_machine(volume__n=64, screen__width=40, screen__height=40,
                  memory__organisation="skewed", memory__copies=1, rdp__span_setup_ns=0)
    stream = ray_stream(cfg, resolve_geometry(cfg, None))
    t = machine_timing(cfg)
    ev = simulate_event(t, stream)
    vec = simulate_vector(t, stream)
    assert vec.frame_time_ps == ev.frame_time_ps
    assert vec.units["pvm"].busy_ps == ev.units["pvm"].busy_ps \
        == int(stream.pvm_cycles.sum()) * t.memory_cycle_ps
    an = simulate_analytic(t, stream)
    assert an.why.startswith("approximate")
    assert an.frame_time_ps <= ev.frame_time_ps <= an.frame_time_ps + an.error_bound_ps
    auto = run_tier("auto", t, stream)
    assert auto.frame_time_ps == ev.frame_time_ps and "vector" in auto.why
    samp = run_tier("sampled", t, stream, seed=3)
    assert samp.ci_ps[0] <= ev.frame_time_ps <= samp.ci_ps[1]


def test_analytic_from_counts_alone_says_it_assumes_no_conflicts(make_machine):
    cfg = make_machine(volume__n=64, memory__organisation="skewed", memory__copies=1)
    r = simulate_analytic(machine_timing(cfg), pixels=100, dispatched=50)
    assert r.why.startswith("approximate") and "bank conflicts" in r.why
    assert r.error_bound_ps is None


def test_tiers_refuse_a_skewed_timing_without_per_ray_costs(make_machine):
    from dse.machine import full_stream
    cfg = make_machine(volume__n=64, memory__organisation="skewed", memory__copies=1)
    with pytest.raises(ValueError, match="pvm_cycles"):
        run_tier("vector", machine_timing(cfg), full_stream(10))


def test_skewed_needs_one_copy(make_machine):
    with pytest.raises(InputError) as ei:
        make_machine(memory__organisation="skewed")
    assert "memory.copies" in str(ei.value) and "must be 1" in str(ei.value)


def test_inconsistent_inputs_are_refused():
    from dse.machine.raystream import RayStream
    with pytest.raises(ValueError, match="2 pvm_cycles for 3 rays"):
        RayStream(pixels=3, gaps=np.ones(3, np.int64), trailing=0,
                  pvm_cycles=np.ones(2, np.int64))
    with pytest.raises(ValueError, match="modules and n_planes must be >= 1"):
        skewed_ray_cycles(np.zeros(1, int), np.ones(1, int), np.zeros(1), np.zeros((1, 2)),
                          np.zeros((1, 2)), (4, 4, 4), 4, 0, "discrete", False)


def test_a_beam_stream_too_large_for_memory_is_an_input_error(make_machine):
    cfg = make_machine(volume__n=16384, rdp__dispatch="beams", memory__organisation="skewed",
                  memory__copies=1)
    with pytest.raises(InputError) as ei:
        ray_stream(cfg, resolve_geometry(cfg, None))
    assert "beam order" in str(ei.value) and "rdp.dispatch" in str(ei.value)
