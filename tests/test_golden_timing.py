"""Golden modelled latencies and frame times (tests/golden/timing.json).

Rewritten only with ``pytest --update-golden``; otherwise compared within 1e-9.
"""

from __future__ import annotations

from dse.api import simulate
from dse.config import load_machine, load_scene

from conftest import MODELS, SCENES, golden_compare

CASES = {
    "paper-full-screen": ({"rdp.culling": False}, None),
    "paper-standard-view": ({}, None),
    "paper-axis-front": ({}, "axis-front.yaml"),
    "slow-vcp": ({"vcp.node_latency_ns": 250, "screen.width": 128, "screen.height": 128}, None),
    "piped-vcp": ({"vcp.node_latency_ns": 250, "vcp.node_pipeline_stages": 3,
                   "screen.width": 128, "screen.height": 128}, None),
    "n256-32-nodes": ({"volume.n": 256, "vmu.nodes": 32, "screen.width": 96,
                       "screen.height": 96}, "close-oblique.yaml"),
    "continuous": ({"vmu.interpolation": "continuous", "screen.width": 128,
                    "screen.height": 128}, None),
    "fast-memory-vcp-bound": ({"memory.cycle_ns": 25, "screen.width": 128,
                               "screen.height": 128}, None),
    "n64-one-pixel": ({"volume.n": 64, "screen.width": 1, "screen.height": 1}, None),
    "with-load": ({"host.load_volume": True, "volume.n": 128, "screen.width": 64,
                   "screen.height": 64}, None),
}


def _golden() -> dict:
    import json
    from conftest import GOLDEN
    return json.loads((GOLDEN / "timing.json").read_text())


def _run(fidelity: str, cases: dict = CASES, extra: dict | None = None) -> dict:
    out = {}
    for name, (over, scene) in cases.items():
        cfg = load_machine(MODELS / "akashi92.yaml", list({**over, **(extra or {})}.items()))
        sc = load_scene(SCENES / scene) if scene else None
        r = simulate(cfg, sc, fidelity=fidelity).to_json()
        out[name] = {k: r[k] for k in ("frame_time_s", "rays_dispatched", "latency_s",
                                       "initiation_interval_s", "bottleneck")}
    return out


def test_event_model_matches_golden_values(update_golden):
    golden_compare("timing.json", _run("event"), update_golden)


def test_vector_tier_matches_the_same_golden_values():
    golden_compare("timing.json", _run("vector"), update=False)


def test_closed_form_matches_the_golden_values_where_it_is_exact():
    # The RDP's span set-ups (cull_mode spans, the default) make the closed form a lower
    # bound on culled views; without culling, or with free set-ups, it is exact.
    exact = {name: (over, scene) for name, (over, scene) in CASES.items()
             if over.get("rdp.culling") is False}
    assert exact, "no case where the closed form is exact"
    got = _run("analytic", exact)
    want = _run("event", exact)
    assert got == want
    free = _run("analytic", CASES, {"rdp.span_setup_ns": 0})
    assert free == _run("event", CASES, {"rdp.span_setup_ns": 0})
    for name, r in _run("analytic").items():
        assert r["frame_time_s"] <= _golden()[name]["frame_time_s"] + 1e-15, name
