"""``dse need`` one knob at a time: the loosest value of each knob that meets a target frame
rate, found by bisection (:mod:`dse.optimize.need_bisect`)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from dse.api import simulate
from dse.errors import InputError
from dse.optimize.need_bisect import requirements

SMALL = dict(volume__n=64, screen__width=48, screen__height=48, rdp__culling=False)


def _frame(make_machine, **over):
    """The frame time (ps, vector tier) of the defaults with ``over``."""
    return simulate(make_machine(**over), fidelity="vector").frame_time_ps


def test_the_needed_memory_cycle_is_the_loosest_to_the_picosecond(make_machine):
    fps = 5000.0                       # 200 us for 48 x 48 rays: about 86.8 ns per ray
    rep = requirements(make_machine(**SMALL), fps=fps, knobs=("memory.cycle_ns",))
    (r,) = rep.requirements
    target = int(1e12 / fps)
    assert r.needed is not None and r.needed < 100
    assert _frame(make_machine, memory__cycle_ns=r.needed, **SMALL) <= target
    assert _frame(make_machine, memory__cycle_ns=round(r.needed + 0.001, 3), **SMALL) > target
    assert not rep.met and r.frame_time_s <= rep.target_frame_s


def test_a_knob_that_cannot_meet_the_target_names_what_limits(make_machine):
    # Memory infinitely fast: the VCP (80 ns per ray, not pipelined) still limits.
    rep = requirements(make_machine(**SMALL), fps=1e12 / (48 * 48 * 70_000),
                       knobs=("memory.cycle_ns", "all-times"))
    mem, scale = rep.requirements
    assert mem.needed is None and "vcp" in mem.note and mem.bottleneck == "vcp"
    assert scale.needed is not None and scale.needed < 1


def test_pipelines_needed_and_their_memory(make_machine):
    rep = requirements(make_machine(**SMALL), fps=1e12 / (48 * 48 * 60_000),
                       knobs=("pvm.count", "pvm.count+rdp.count"))
    one_rdp, own = rep.requirements
    assert one_rdp.needed == 2 and own.needed == 2
    assert one_rdp.memory_bytes == 2 * rep.memory_bytes
    # Beyond two pipelines the RDP and SP (50 ns per ray) limit: 40 ns per ray cannot be met.
    rep = requirements(make_machine(**SMALL), fps=1e12 / (48 * 48 * 40_000),
                       knobs=("pvm.count",))
    assert rep.requirements[0].needed is None and "rdp" in rep.requirements[0].note


def test_bad_target_and_knob_are_input_errors(make_machine):
    with pytest.raises(InputError, match="--fps"):
        requirements(make_machine(**SMALL), fps=0)
    with pytest.raises(InputError, match="unknown knob"):
        requirements(make_machine(**SMALL), fps=10, knobs=("memory.speed",))


def test_dse_need_answers_512_cubed_at_60_frames_per_second(root_dir):
    out = subprocess.run([sys.executable, "-m", "dse", "need", "--fps", "60", "--set",
                          "volume.n=512", "--set", "rdp.culling=false", "--json"],
                         capture_output=True, text=True, check=True, cwd=root_dir)
    j = json.loads(out.stdout)
    need = {r["key"]: r for r in j["requirements"]}
    assert j["met"] is False and j["rays_dispatched"] == 512 * 512
    # 16.67 ms for 262,144 rays: 63.6 ns per ray, but memory alone cannot (the VCP limits).
    assert need["memory.cycle_ns"]["needed"] is None
    assert need["all-times"]["needed"] == pytest.approx(0.6358, abs=1e-3)
    assert need["pvm.count"]["needed"] == 2
    bad = subprocess.run([sys.executable, "-m", "dse", "need", "--fps", "-1"],
                         capture_output=True, text=True, cwd=root_dir)
    assert bad.returncode == 2 and "--fps" in bad.stderr and "Traceback" not in bad.stderr
