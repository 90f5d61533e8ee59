"""The event model of the same config and scene, in the twin's clock: what ``dse
simulate`` gives, nothing read back from the twin's simulation.

``model_frame`` runs :func:`dse.api.simulate` (the event tier) on the machine config as
the user wrote it (with the fixed-point keys ``dse rtl`` fills in, ``defaults_applied``)
and converts its frame and its counters to clocks of ``rtl.clock_ns``: per unit busy,
blocked and rays (the TimingResult's), starved where the model's counters give it (an
unpipelined unit's frame less its busy and blocked time; 0 for the RDP, a source; none
for a unit holding several rays), and each FIFO's largest occupancy.
"""

from __future__ import annotations

__all__ = ["model_frame", "ModelFrame", "compare_counters"]

from dataclasses import dataclass


@dataclass(frozen=True)
class ModelFrame:
    """The event model's frame in clocks.  cycles: the frame; units: per unit busy,
    starved, blocked, rays_in, rays_out (None where the model has no such counter);
    fifos: per FIFO {"max_occupancy"}; bottleneck: the unit the model names; result:
    the TimingResult."""
    cycles: float
    units: dict
    fifos: dict
    bottleneck: str
    result: object


def _clocks(ps: int, clock_ps: int) -> float:
    """``ps`` in clocks (an int when whole)."""
    q, r = divmod(ps, clock_ps)
    return q if r == 0 else ps / clock_ps


def model_frame(cfg, scene, source: str = "(scene)", base_dir=None) -> ModelFrame:
    """The event model's frame of machine ``cfg`` on ``scene`` (``source``, ``base_dir``:
    the scene's name and folder) in clocks of ``cfg.rtl.clock_ns``."""
    from ..api import simulate
    from ..machine.timing import ns_to_ps
    res = simulate(cfg, scene, fidelity="event", source=source, base_dir=base_dir)
    clock_ps = ns_to_ps(cfg.rtl.clock_ns)
    frame = res.frame_time_ps
    units = {}
    visited = (res.rays_dispatched if cfg.rdp.culling and cfg.rdp.cull_mode == "spans"
               else res.rays_total)
    for name, u in res.units.items():
        capacity = -(-u.latency_ps // u.interval_ps) if u.interval_ps else 1
        if name == "rdp":
            starved = 0
        elif capacity == 1:
            starved = _clocks(frame - u.busy_ps - u.blocked_ps, clock_ps)
        else:
            starved = None
        units[name] = {"busy": _clocks(u.busy_ps, clock_ps), "starved": starved,
                       "blocked": _clocks(u.blocked_ps, clock_ps),
                       "rays_in": visited if name == "rdp" else u.rays, "rays_out": u.rays}
    fifos = {k: {"max_occupancy": v} for k, v in _fifo_max(cfg, scene, source, base_dir,
                                                            res).items()}
    return ModelFrame(cycles=_clocks(frame, clock_ps), units=units, fifos=fifos,
                      bottleneck=res.bottleneck, result=res)


def _fifo_max(cfg, scene, source, base_dir, res) -> dict:
    """Each FIFO's largest occupancy over a time of positive length: the vector tier's
    (exact, its units the event tier's), since the event tier's counter also counts a
    ray taken at the very instant it entered when the kernel runs the put before the
    get (docs/rtl.md, mechanisms); the event tier's when the vector tier cannot run the
    config or its units differ."""
    from ..api import simulate
    try:
        vec = simulate(cfg, scene, fidelity="vector", source=source, base_dir=base_dir)
    except (ValueError, NotImplementedError):
        return res.fifo_max_occupancy
    if vec.units != res.units or vec.frame_time_ps != res.frame_time_ps:
        return res.fifo_max_occupancy
    return vec.fifo_max_occupancy


def compare_counters(rtl: dict, model: dict) -> list[str]:
    """The counters that differ between the twin's ``rtl`` and the model's ``model``
    ({name: {field: value}}; a field the model has as None is not compared), as
    ``"unit.field rtl R model M"`` strings."""
    out = []
    for name, fields in model.items():
        for f, mv in fields.items():
            if mv is None:
                continue
            rv = rtl.get(name, {}).get(f)
            if rv != mv:
                out.append(f"{name}.{f} rtl {rv} model {mv}")
    return out
