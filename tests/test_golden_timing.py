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
    "fast-memory-rdp-bound": ({"memory.cycle_ns": 25, "screen.width": 128,
                               "screen.height": 128}, None),
    "n64-one-pixel": ({"volume.n": 64, "screen.width": 1, "screen.height": 1}, None),
    "with-load": ({"host.load_volume": True, "volume.n": 128, "screen.width": 64,
                   "screen.height": 64}, None),
}


def _run(fidelity: str) -> dict:
    out = {}
    for name, (over, scene) in CASES.items():
        cfg = load_machine(MODELS / "akashi92.yaml", list(over.items()))
        sc = load_scene(SCENES / scene) if scene else None
        r = simulate(cfg, sc, fidelity=fidelity).to_json()
        out[name] = {k: r[k] for k in ("frame_time_s", "rays_dispatched", "latency_s",
                                       "initiation_interval_s", "bottleneck")}
    return out


def test_event_model_matches_golden_values(update_golden):
    golden_compare("timing.json", _run("event"), update_golden)


def test_closed_form_matches_the_same_golden_values():
    golden_compare("timing.json", _run("analytic"), update=False)
