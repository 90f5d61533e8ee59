"""The auto tier's choice, what every result carries, and the tiers on the command line."""

from __future__ import annotations

import json

import pytest

from dse.api import simulate
from dse.tiers import FIDELITIES
from dse.cli import main
from dse.config import load_machine
from dse.errors import InputError
from dse.machine import machine_timing
from dse.tiers.choose import choose_tier


#: A small screen, and an RDP that tests pixels at no cost unless a case says so (the
#: closed form is exact on it).
SMALL = [("screen.width", 48), ("screen.height", 48), ("rdp.cull_mode", "pixels"),
         ("rdp.pixel_test_ns", 0)]


def _cfg(*over):
    return load_machine(None, SMALL + list(over))


def test_every_tier_is_offered():
    assert set(FIDELITIES) == {"analytic", "vector", "event", "sampled", "auto"}


def test_auto_picks_analytic_where_the_closed_form_is_exact():
    r = simulate(_cfg(), fidelity="auto")
    assert r.fidelity == "analytic" and r.why.startswith("auto: analytic")
    assert r.extra["requested_fidelity"] == "auto"
    assert r.frame_time_ps == simulate(_cfg(), fidelity="event").frame_time_ps


@pytest.mark.parametrize("over, reason", [
    (("rdp.pixel_test_ns", 20), "culled pixels"),
    (("rdp.cull_mode", "spans"), "span set-ups"),
    (("memory.refresh_ns", 200), "refresh"),
])
def test_auto_picks_vector_and_says_why_the_closed_form_is_not_exact(over, reason):
    extra = [("memory.refresh_interval_ns", 1000)] if over[0].startswith("memory") else []
    cfg = _cfg(over, *extra)
    r = simulate(cfg, fidelity="auto")
    assert r.fidelity == "vector" and reason in r.why
    assert r.frame_time_ps == simulate(cfg, fidelity="event").frame_time_ps


def test_auto_within_allowed_tiers_takes_the_most_accurate_when_none_is_exact():
    t = machine_timing(_cfg(("rdp.pixel_test_ns", 20)))
    assert choose_tier(t, 100, 50, ("analytic", "sampled"))[0] == "sampled"
    assert choose_tier(t, 100, 50, ("analytic",))[0] == "analytic"
    assert choose_tier(t, 100, 50, ("event", "sampled"))[0] == "event"
    tier, why = choose_tier(t, 100, 50, ("analytic",))
    assert "no allowed tier is exact" in why


def test_every_result_carries_its_fidelity_and_its_error_measure():
    cfg = load_machine(None, [("rdp.pixel_test_ns", 20)])
    for fid in ("analytic", "vector", "event", "sampled", "auto"):
        j = simulate(cfg, fidelity=fid).to_json()
        assert j["fidelity"] in ("analytic", "vector", "event", "sampled")
        if j["fidelity"] == "sampled":
            lo, hi = j["ci_s"]
            assert lo <= j["frame_time_s"] <= hi
        elif j["fidelity"] == "analytic":
            assert "error_bound_s" not in j and j["why"].startswith("approximate")
        else:
            assert j["error_bound_s"] == 0.0


def test_multi_frame_results_give_the_run_and_every_frame_end():
    cfg = _cfg(("run.frames", 3), ("sp.frame_filter_ns", 1000))
    j = simulate(cfg, fidelity="vector").to_json()
    assert j["frames"] == 3 and len(j["frame_ends_s"]) == 3
    assert j["run_s"] == j["frame_ends_s"][-1]
    assert j["frame_time_s"] == pytest.approx(j["frame_ends_s"][2] - j["frame_ends_s"][1])


def test_bad_allow_list_is_an_input_error():
    with pytest.raises(InputError, match="--allow.*must list one or more of"):
        simulate(_cfg(), fidelity="auto", allow=("analytic", "fast"))


def test_cli_runs_every_tier_and_prints_the_interval(capsys, models_dir):
    model = str(models_dir / "akashi92.yaml")
    for fid in ("vector", "sampled", "auto"):
        assert main(["simulate", model, "--set", "screen.width=32", "--set", "screen.height=32",
                     "--set", "rdp.pixel_test_ns=10", "--fidelity", fid, "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["rays_total"] == 1024
    assert main(["simulate", model, "--set", "screen.width=32", "--set", "screen.height=32",
                 "--fidelity", "sampled"]) == 0
    assert "99% interval:" in capsys.readouterr().out


def test_cli_refuses_allow_without_auto(capsys, models_dir):
    code = main(["simulate", str(models_dir / "akashi92.yaml"), "--allow", "vector"])
    assert code == 2
    assert "--allow" in capsys.readouterr().err
