"""The result of a timing question, the same for every fidelity tier.

Times are integer picoseconds inside (the event model's time base); :meth:`TimingResult.
to_json` gives seconds, with the unit in every key's name.  :func:`pick_bottleneck` is the
one rule every tier names the bottleneck by.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from ..machine.timing import UNIT_ORDER

__all__ = ["UnitStats", "TimingResult", "PS", "hardware_fields", "per_instance_busy",
           "pick_bottleneck"]

PS = 1e-12  # seconds per picosecond (the model's time base)


@dataclass(frozen=True)
class UnitStats:
    """What one unit did during the frame (times in ps).

    ``busy_ps``: time spent serving rays; ``blocked_ps``: time finished rays waited for
    room in the next FIFO; ``rays``: rays served; ``interval_ps`` and ``latency_ps``: the
    unit's time between two rays and one ray's time through it (from the machine's
    timing, not measured).
    """
    busy_ps: int
    blocked_ps: int = 0
    rays: int = 0
    interval_ps: int = 0
    latency_ps: int = 0
    #: Copies of the unit (several pipelines or RDPs); busy and blocked are their sums.
    instances: int = 1


@dataclass(frozen=True)
class TimingResult:
    """Frame timing.  Times are integer ps inside; ``to_json`` gives seconds.

    ``fidelity`` names the tier that ran; ``frame_time_ps`` is the first frame's end (the
    steady-state period with several frames); ``rays_total`` the pixels tested and
    ``rays_dispatched`` the rays sent; ``latency_ps`` the first ray's way through the
    empty pipeline; ``initiation_interval_ps`` the mean time between two stored pixels;
    ``bottleneck`` the busiest unit (:func:`pick_bottleneck`); ``units`` each unit's
    :class:`UnitStats`.  The event and vector tiers add per-ray latencies and FIFO
    occupancies, the event tier its event count; ``error_bound_ps`` is 0 for an exact
    answer and None when the tier gives none; ``why`` says what the tier assumed.
    """
    fidelity: str
    frame_time_ps: int
    rays_total: int
    rays_dispatched: int
    latency_ps: int
    initiation_interval_ps: float
    bottleneck: str
    units: dict[str, UnitStats]
    load_ps: int = 0
    ray_latency_mean_ps: Optional[float] = None
    ray_latency_max_ps: Optional[int] = None
    fifo_mean_occupancy: dict[str, float] = field(default_factory=dict)
    fifo_max_occupancy: dict[str, int] = field(default_factory=dict)
    events: Optional[int] = None
    wall_s: float = 0.0
    error_bound_ps: Optional[float] = None
    why: str = ""
    extra: dict[str, Any] = field(default_factory=dict)
    #: 99 % confidence interval of the frame time (sampled tier), ps.
    ci_ps: Optional[tuple[float, float]] = None
    #: Frames simulated back to back; with more than one, frame_time_ps is the
    #: steady-state period and run_ps the end of the last frame.
    frames: int = 1
    run_ps: Optional[int] = None
    frame_ends_ps: tuple[int, ...] = ()
    #: Volume memory in bytes, every copy and buffer (``dse.machine.hardware``).
    memory_bytes: Optional[int] = None
    #: Hardware part counts (``dse.machine.hardware.hardware_cost``).
    cost: dict[str, int] = field(default_factory=dict)
    #: Time the SCU spent loading volumes over the host link during the run, ps.
    scu_busy_ps: int = 0

    @property
    def frame_bottleneck(self) -> str:
        """What limits the frame: ``bottleneck`` (the busiest unit of the ray pipeline),
        or ``scu`` when the SCU's volume loads over the host link took longer than that
        unit's busy time (a time-varying volume on a slow link)."""
        st = self.units.get(self.bottleneck)
        top = (st.busy_ps / st.instances) if st is not None else 0
        return "scu" if self.scu_busy_ps > top else self.bottleneck

    @property
    def frame_time_s(self) -> float:
        """The frame time in seconds."""
        return self.frame_time_ps * PS

    @property
    def horizon_ps(self) -> int:
        """The time the unit statistics cover: the frame, or the whole run of several."""
        return self.run_ps if (self.frames > 1 and self.run_ps) else self.frame_time_ps

    def utilization(self) -> dict[str, float]:
        """Busy fraction of each unit over the frame (over the run when frames > 1); a
        unit with several instances: the mean over them."""
        T = self.horizon_ps
        return {k: (v.busy_ps / (T * v.instances) if T > 0 else 0.0)
                for k, v in self.units.items()}

    def to_json(self) -> dict[str, Any]:
        """Plain JSON-safe dict, times in seconds (names carry units)."""
        out: dict[str, Any] = {
            "fidelity": self.fidelity,
            "frame_time_s": self.frame_time_ps * PS,
            "frames_per_s": (1.0 / (self.frame_time_ps * PS)) if self.frame_time_ps else None,
            "rays_total": self.rays_total,
            "rays_dispatched": self.rays_dispatched,
            "rays_culled": self.rays_total - self.rays_dispatched,
            "latency_s": self.latency_ps * PS,
            # the same figure under a name that says what it is (latency_s is kept)
            "empty_pipeline_latency_s": self.latency_ps * PS,
            "initiation_interval_s": self.initiation_interval_ps * PS,
            "bottleneck": self.bottleneck,
            "frame_bottleneck": self.frame_bottleneck,
            "utilization": self.utilization(),
            "units": {k: {"busy_s": v.busy_ps * PS, "blocked_s": v.blocked_ps * PS,
                          "rays": v.rays, "interval_s": v.interval_ps * PS,
                          "latency_s": v.latency_ps * PS,
                          **({"instances": v.instances} if v.instances != 1 else {})}
                      for k, v in self.units.items()},
            "load_s": self.load_ps * PS,
            "wall_s": self.wall_s,
        }
        if self.ray_latency_mean_ps is not None:
            # dispatch to stored pixel, averaged over the frame's rays, queueing included
            out["ray_latency_mean_s"] = self.ray_latency_mean_ps * PS
            out["ray_latency_max_s"] = self.ray_latency_max_ps * PS
        if self.fifo_mean_occupancy:
            out["fifo_mean_occupancy"] = self.fifo_mean_occupancy
            out["fifo_max_occupancy"] = self.fifo_max_occupancy
        if self.events is not None:
            out["events"] = self.events
        if self.error_bound_ps is not None:
            out["error_bound_s"] = self.error_bound_ps * PS
        if self.ci_ps is not None:
            out["ci_s"] = [self.ci_ps[0] * PS, self.ci_ps[1] * PS]
        if self.frames > 1:
            out["frames"] = self.frames
            out["run_s"] = (self.run_ps or 0) * PS
            out["frame_ends_s"] = [t * PS for t in self.frame_ends_ps]
        if self.memory_bytes is not None:
            out["memory_bytes"] = self.memory_bytes
        if self.cost:
            out["cost"] = dict(self.cost)
        if self.why:
            out["why"] = self.why
        out.update(self.extra)
        return out


def hardware_fields(timing) -> dict[str, Any]:
    """``memory_bytes``, ``cost`` and the SCU's load time over the run of a
    ``MachineTiming``, as TimingResult keywords."""
    scu = timing.load_ps + (timing.frames - 1) * timing.reload_ps
    return {"memory_bytes": int(timing.memory_bytes), "cost": timing.cost_dict,
            "scu_busy_ps": int(scu)}


def per_instance_busy(stats: dict[str, UnitStats]) -> dict[str, float]:
    """Busy time per unit instance: what the bottleneck is picked on."""
    return {k: (v.busy_ps / v.instances if v.instances > 1 else v.busy_ps)
            for k, v in stats.items()}


def pick_bottleneck(busy: dict[str, float]) -> str:
    """The unit busiest over the frame, from each unit's busy time (per instance, with
    several pipelines or RDPs: :func:`per_instance_busy`); ties go to the upstream unit
    (RDP, PVM, LUT, VCP, SP order); ``"none"`` when no unit was busy."""
    best, best_busy = "none", 0
    for name in UNIT_ORDER:
        b = busy.get(name, 0)
        if b > best_busy:
            best, best_busy = name, b
    return best
