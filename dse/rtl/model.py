"""The event model run with the twin's own unit times (one clock = 1 ns = 1000 ps).

``model_config`` sets every timing key of the machine from the RTL's cycle counts per unit
(``sim.RtlFrame.unit_cycles``); ``model_cycles`` runs the event tier on the same scene
(its ray stream from the same fixed-point RDP, ``rdp.setup_bits``) and gives the frame in
clocks.  That the two agree exactly is the check: the RTL is the ground truth, and every
difference is a mechanism the model lacks (docs/rtl.md).
"""

from __future__ import annotations

__all__ = ["model_config", "model_cycles", "timing_overrides"]


def timing_overrides(unit_cycles: dict) -> list[tuple[str, object]]:
    """The model keys that carry the RTL's unit times, in clocks (as ns)."""
    u = unit_cycles
    stages = u["vcp"]["stages_per_level"]
    return [("rdp.pixel_test_ns", u["rdp"]["pixel_test"]),
            ("rdp.ray_setup_ns", u["rdp"]["ray_setup"]),
            ("memory.cycle_ns", 1), ("memory.refresh_ns", 0), ("memory.refresh_interval_ns", 0),
            # Per pass (folded nodes pay per pass in the LUT and VCP: docs/machine-model.md).
            ("lut.latency_ns", u["lut"]["latency"] - (u["lut"]["interval"] - 1)),
            ("lut.pipeline_stages", 1),
            ("vcp.node_latency_ns", stages), ("vcp.node_pipeline_stages", stages),
            ("sp.pixel_ns", u["sp"]["interval"]), ("sp.frame_filter_ns", 0),
            ("host.load_volume", False), ("host.reload_per_frame", False)]


def model_config(cfg, unit_cycles: dict):
    """``cfg`` with the RTL's unit times (and the RDP's way of culling: a test per pixel in
    scanline order, where the model has other ways)."""
    from ..config.load import machine_from_dict
    over = timing_overrides(unit_cycles)
    if not cfg.rdp.culling:
        # The model tests no pixel without culling; the RTL's RDP still computes every
        # ray's set-up (the same clocks): they are the ray's set-up then.
        u = unit_cycles["rdp"]
        over.append(("rdp.ray_setup_ns", u["pixel_test"] + u["ray_setup"]))
    fields = type(cfg.rdp).model_fields
    for key, value in (("cull_mode", "pixels"), ("order", "scanline")):
        if key in fields:
            over.append((f"rdp.{key}", value))
    return machine_from_dict(cfg.model_dump(mode="json"), "(rtl unit times)", over)


def model_cycles(cfg, scene, unit_cycles: dict, source: str = "(scene)", base_dir=None):
    """(clocks of the event model's frame, its TimingResult)."""
    from ..api import simulate
    res = simulate(model_config(cfg, unit_cycles), scene, fidelity="event", source=source,
                   base_dir=base_dir)
    ps = res.frame_time_ps
    return ps / 1000.0, res
