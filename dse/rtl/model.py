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
    """``cfg`` with the RTL's unit times.  The RDP culls as ``cfg`` says (the twin builds
    both ``rdp.cull_mode``s), in scanline order (the only order it builds)."""
    from ..config.load import machine_from_dict
    over = timing_overrides(unit_cycles)
    u = unit_cycles["rdp"]
    if not cfg.rdp.culling or cfg.rdp.cull_mode == "spans":
        # The model tests no pixel without culling, nor inside a span; the RTL's RDP
        # computes every visited pixel's set-up in the same clocks (its test included):
        # they are the ray's set-up then.
        over.append(("rdp.ray_setup_ns", u["pixel_test"] + u["ray_setup"]))
    if cfg.rdp.culling and cfg.rdp.cull_mode == "spans":
        over.append(("rdp.span_setup_ns", u["span_setup"]))
    # The twin's banks deliver a read in the clock after its address: access = cycle.
    over.append(("memory.access_ns", 1))
    return machine_from_dict(cfg.model_dump(mode="json"), "(rtl unit times)", over)


def model_cycles(cfg, scene, unit_cycles: dict, source: str = "(scene)", base_dir=None):
    """(clocks of the event model's frame, its TimingResult): machine ``cfg`` with the
    RTL's ``unit_cycles`` (:func:`model_config`) on ``scene`` in the event tier
    (``source``, ``base_dir``: the scene's name and folder).  One clock is 1 ns."""
    from ..api import simulate
    res = simulate(model_config(cfg, unit_cycles), scene, fidelity="event", source=source,
                   base_dir=base_dir)
    ps = res.frame_time_ps
    return ps / 1000.0, res
