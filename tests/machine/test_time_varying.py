"""Time-varying volumes: reload per frame, 3 copies or one broadcast, one or two buffers."""

from __future__ import annotations

import pytest

from dse.api import simulate
from dse.config import load_machine

NS = 1000
SMALL = dict(volume__n=32, screen__width=16, screen__height=16, host__link_mb_per_s=1.0,
             host__reload_per_frame=True, run__frames=3)


def _link_ps(n, copies, mb_per_s=1.0):
    return int(round(copies * n ** 3 * 1e6 / mb_per_s))


def test_three_copies_take_three_times_the_link_of_one_broadcast(make_machine):
    serial = simulate(make_machine(**SMALL), fidelity="vector")
    bc = simulate(make_machine(host__broadcast=True, **SMALL), fidelity="vector")
    render = simulate(make_machine(volume__n=32, screen__width=16, screen__height=16),
                      fidelity="vector").frame_time_ps
    # One buffer: load, then render up to the last read, then the next load.
    assert serial.frame_time_ps == pytest.approx(_link_ps(32, 3) + render, rel=1e-3)
    assert bc.frame_time_ps == pytest.approx(_link_ps(32, 1) + render, rel=1e-3)
    assert serial.frame_bottleneck == bc.frame_bottleneck == "scu"
    assert serial.bottleneck == "pvm"      # the ray pipeline's own busiest unit


def test_a_second_volume_buffer_hides_the_render_behind_the_link(make_machine):
    double = simulate(make_machine(host__broadcast=True, host__overlap=True, **SMALL),
                      fidelity="vector")
    assert double.frame_time_ps == _link_ps(32, 1)      # the link is the whole period
    one = simulate(make_machine(host__broadcast=True, **SMALL), fidelity="vector")
    assert double.memory_bytes == 2 * one.memory_bytes == 2 * 3 * 32 ** 3


def test_the_time_varying_model_files_differ_only_in_their_load_scheme(models_dir):
    names = ["akashi92-timevarying", "akashi92-timevarying-broadcast",
             "akashi92-timevarying-double"]
    cfgs = [load_machine(models_dir / f"{n}.yaml") for n in names]
    assert [c.host.reload_per_frame for c in cfgs] == [True] * 3
    assert [(c.host.broadcast, c.host.overlap) for c in cfgs] == [(False, False), (True, False),
                                                                  (True, True)]
