"""Golden frame times of the behaviours that make the closed form inexact (event model).

tests/golden/behaviours.json was written once with ``pytest --update-golden``; the vector
tier must reproduce the same values (it equals the event model to the picosecond).
"""

from __future__ import annotations

import pytest

from dse.api import simulate
from dse.config import load_machine


SMALL = {"screen.width": 96, "screen.height": 96}
CASES = {
    "bursty-rdp": {"rdp.cull_mode": "pixels", "rdp.pixel_test_ns": 40},
    "bursty-shallow-fifo-slow-vcp": {"rdp.cull_mode": "pixels", "rdp.pixel_test_ns": 20,
                                     "vcp.node_latency_ns": 120, "fifo.rdp_pvm": 1},
    "slow-spans-rdp-bound": {"rdp.span_setup_ns": 4000},
    "spans-in-tiles": {"rdp.order": "tiles", "rdp.tile_px": 8},
    "access-outlasts-cycle": {"memory.access_ns": 260, "fifo.pvm_lut": 1},
    "access-inside-cycle": {"memory.access_ns": 60},
    "page-dram-scanline": {"memory.kind": "page_dram", "memory.cycle_ns": 190,
                           "memory.page_hit_ns": 55, "memory.access_ns": 100},
    "page-dram-tiles": {"memory.kind": "page_dram", "memory.cycle_ns": 190,
                        "memory.page_hit_ns": 55, "memory.access_ns": 100,
                        "rdp.order": "tiles", "rdp.tile_px": 8},
    "refresh": {"memory.refresh_interval_ns": 2000, "memory.refresh_ns": 200},
    "refresh-continuous": {"vmu.interpolation": "continuous",
                           "memory.refresh_interval_ns": 1500, "memory.refresh_ns": 300},
    "contention-slow-sp": {"memory.cycle_ns": 25, "sp.pixel_ns": 140, "fifo.pvm_lut": 1,
                           "fifo.lut_vcp": 1, "fifo.vcp_sp": 1},
    "filter-one-memory": {"run.frames": 3, "sp.frame_filter_ns": 200_000},
    "filter-two-memories": {"run.frames": 3, "sp.frame_filter_ns": 2_000_000,
                            "sp.double_buffer": True},
    "reload-serial": {"run.frames": 3, "host.reload_per_frame": True, "volume.n": 64,
                      "host.link_mb_per_s": 1000},
    "reload-overlap-broadcast": {"run.frames": 3, "host.reload_per_frame": True,
                                 "volume.n": 64, "host.link_mb_per_s": 1000,
                                 "host.overlap": True, "host.broadcast": True},
}


def _run(models_dir, fidelity: str) -> dict:
    out = {}
    for name, over in CASES.items():
        cfg = load_machine(models_dir / "akashi92.yaml", list({**SMALL, **over}.items()))
        r = simulate(cfg, fidelity=fidelity).to_json()
        out[name] = {k: r[k] for k in ("frame_time_s", "rays_dispatched", "bottleneck")}
        if "frame_ends_s" in r:
            out[name]["frame_ends_s"] = r["frame_ends_s"]
    return out


def test_event_model_matches_golden_behaviours(models_dir, golden_compare):
    golden_compare("behaviours.json", _run(models_dir, "event"))


@pytest.mark.parametrize("fidelity", ["vector"])
def test_vector_tier_matches_the_same_golden_behaviours(fidelity, models_dir, golden_compare):
    golden_compare("behaviours.json", _run(models_dir, fidelity), update=False)
