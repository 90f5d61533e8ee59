"""``dse need --knob``: each knob's loosest value for a target frame rate, by bisection.

The one-knob-at-a-time answer to the inverse question (what must a machine have
to render a scene at a target frame rate?); :mod:`dse.optimize.need_search`
answers it for several knobs moved together, by a search.  For a machine, a
scene and a target (frames per second), each *knob* is solved on its own, the
others held at the machine's values:

* a time (``memory.cycle_ns``, ``rdp.ray_setup_ns``, ``sp.pixel_ns``,
  ``vcp.node_latency_ns``, ``lut.latency_ns``): the largest value, to the
  picosecond, whose frame still meets the target (or "cannot": even at 1 ps
  another unit is too slow, and which one);
* a count (``pvm.count``, fed by one RDP; ``pvm.count+rdp.count``, one RDP
  per pipeline): the smallest count that meets it;
* ``all-times``: one factor on every unit time at once (memory cycle, RDP test
  and set-up, LUT, VCP node, SP): the largest factor that meets it, i.e. the
  whole machine's speed-up needed when no single unit can do it alone.

Every candidate is timed by an exact tier (``auto``) on the scene's ray
stream, built once: the frame time is monotone in every service time (the
model is a max-plus system), so bisection finds the loosest value exactly.
Counts are searched by doubling, then bisection, up to ``MAX_COUNT``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..config.load import machine_from_dict
from ..config.machine import MachineConfig
from ..config.scene import SceneConfig
from ..errors import InputError

__all__ = ["Requirement", "NeedReport", "requirements", "check_fps", "DEFAULT_KNOBS", "KNOBS",
           "MAX_COUNT"]

#: Knob -> (kind, least value).  Times are in ns (solved in whole ps).
KNOBS = {"memory.cycle_ns": ("time", 0.001), "rdp.ray_setup_ns": ("time", 0.0),
         "sp.pixel_ns": ("time", 0.0), "vcp.node_latency_ns": ("time", 0.001),
         "lut.latency_ns": ("time", 0.0), "pvm.count": ("count", 1),
         "pvm.count+rdp.count": ("count", 1), "all-times": ("scale", 0.0)}
#: The unit times ``all-times`` scales together.
SCALED_TIMES = ("memory.cycle_ns", "rdp.pixel_test_ns", "rdp.ray_setup_ns", "lut.latency_ns",
                "vcp.node_latency_ns", "sp.pixel_ns")
DEFAULT_KNOBS = tuple(KNOBS)
MAX_COUNT = 1024
#: Largest time tried when the machine already meets the target with slack (1 ms).
_MAX_TIME_PS = 10 ** 9


@dataclass(frozen=True)
class Requirement:
    """One knob's answer: the loosest value that meets the target (``needed``, in the
    knob's unit; None when none does) beside its ``current`` value, the frame time,
    bottleneck and volume memory there, and a note saying how far it is from now."""
    key: str
    current: float
    needed: Optional[float]
    frame_time_s: float       # at ``needed`` (or at the best value tried when None)
    bottleneck: str           # there
    memory_bytes: int         # there
    note: str


@dataclass(frozen=True)
class NeedReport:
    """The target, the machine as it is, and every knob's requirement."""
    fps: float
    target_frame_s: float
    frame_time_s: float
    bottleneck: str
    rays_dispatched: int
    samples_per_frame: int
    memory_bytes: int
    requirements: tuple[Requirement, ...]

    @property
    def met(self) -> bool:
        """True when the machine as it is meets the target."""
        return self.frame_time_s <= self.target_frame_s

    def to_json(self) -> dict:
        """JSON-safe report (what ``dse need --json`` prints)."""
        return {"fps": self.fps, "target_frame_time_s": self.target_frame_s,
                "frame_time_s": self.frame_time_s, "met": self.met,
                "bottleneck": self.bottleneck, "rays_dispatched": self.rays_dispatched,
                "samples_per_s": self.samples_per_frame * self.fps,
                "memory_bytes": self.memory_bytes,
                "requirements": [{"key": r.key, "current": r.current, "needed": r.needed,
                                  "frame_time_s": r.frame_time_s, "bottleneck": r.bottleneck,
                                  "memory_bytes": r.memory_bytes, "note": r.note}
                                 for r in self.requirements]}


def check_fps(fps: float) -> float:
    """``fps`` when it is a finite number > 0 (a target frame rate); else an InputError
    from ``--fps``."""
    if not 0 < fps < float("inf"):
        raise InputError("must be a number > 0 (frames per second)", source="--fps",
                         value=fps)
    return fps


def _with(cfg: MachineConfig, items) -> MachineConfig:
    """``cfg`` with the ``(key, value)`` overrides ``items``, validated."""
    return machine_from_dict(cfg.model_dump(mode="json"), "(need)", list(items))


class _Timer:
    """Frame time of variants of one machine on one ray stream (built once)."""

    def __init__(self, cfg: MachineConfig, stream) -> None:
        """Time variants of ``cfg`` on ``stream``."""
        self.cfg = cfg
        self.stream = stream

    def result(self, items):
        """(the ``auto`` tier's result, the machine) for ``cfg`` with ``items`` set."""
        from ..tiers.dispatch import run_tier
        from ..machine.timing import machine_timing
        cfg = _with(self.cfg, items)
        return run_tier("auto", machine_timing(cfg), self.stream), cfg


def _solve_time(timer: _Timer, key: str, least: float, target_ps: int):
    """The largest value of time knob ``key`` (at least ``least`` ns), in whole ps,
    whose frame meets ``target_ps``: doubling from the current value, then
    bisection."""
    cur = float(getattr(getattr(timer.cfg, key.split(".")[0]), key.split(".")[1]))
    lo_ps = int(round(least * 1000))
    r, _ = timer.result([(key, lo_ps / 1000)])
    if r.frame_time_ps > target_ps:
        return Requirement(key, cur, None, r.frame_time_s, r.frame_bottleneck,
                           _memory(r), f"cannot: even at {lo_ps / 1000:g} ns the frame is "
                           f"{r.frame_time_s * 1e3:.4g} ms, limited by {r.frame_bottleneck}")
    good, good_r = lo_ps, r
    bad = None
    probe = max(int(round(cur * 1000)), 1)
    while probe <= _MAX_TIME_PS:
        r, _ = timer.result([(key, probe / 1000)])
        if r.frame_time_ps <= target_ps:
            good, good_r = probe, r
            probe *= 2
        else:
            bad = probe
            break
    if bad is None:
        return Requirement(key, cur, good / 1000, good_r.frame_time_s, good_r.frame_bottleneck,
                           _memory(good_r), f"met at any value up to {good / 1000:g} ns "
                           "(searched no further)")
    while bad - good > 1:
        mid = (good + bad) // 2
        r, _ = timer.result([(key, mid / 1000)])
        if r.frame_time_ps <= target_ps:
            good, good_r = mid, r
        else:
            bad = mid
    note = "met now" if good >= cur * 1000 else f"{cur / (good / 1000):.3g}x faster than now"
    return Requirement(key, cur, good / 1000, good_r.frame_time_s, good_r.frame_bottleneck,
                       _memory(good_r), note)


def _memory(r) -> int:
    """Volume memory bytes of a result's machine."""
    return int(r.memory_bytes or 0)


def _solve_count(timer: _Timer, key: str, target_ps: int):
    """The smallest pipeline count (with one RDP, or one per pipeline for
    ``pvm.count+rdp.count``) that meets ``target_ps``: doubling, then bisection."""
    both = key == "pvm.count+rdp.count"
    cur = timer.cfg.pvm.count

    def run(k):
        """The result with ``k`` pipelines."""
        items = [("pvm.count", k), ("rdp.count", k if both else 1)]
        return timer.result(items)[0]

    k, last = 1, None
    while k <= MAX_COUNT:
        last = run(k)
        if last.frame_time_ps <= target_ps:
            break
        k *= 2
    else:
        return Requirement(key, cur, None, last.frame_time_s, last.frame_bottleneck,
                           _memory(last), f"cannot: with {MAX_COUNT} pipelines the frame "
                           f"is {last.frame_time_s * 1e3:.4g} ms, limited by "
                           f"{last.frame_bottleneck}")
    lo, hi, best = k // 2, k, last      # lo fails (or is 0), hi meets
    while hi - lo > 1:
        mid = (lo + hi) // 2
        r = run(mid)
        if r.frame_time_ps <= target_ps:
            hi, best = mid, r
        else:
            lo = mid
    rdp = (f"{hi} RDPs" if hi > 1 else "1 RDP") if both else "one RDP"
    return Requirement(key, cur, hi, best.frame_time_s, best.frame_bottleneck,
                       _memory(best), f"{hi} pipeline{'s' if hi > 1 else ''}, {rdp}")


def _solve_scale(timer: _Timer, key: str, target_ps: int):
    """The largest factor on every unit time of SCALED_TIMES that meets
    ``target_ps`` (a factor below 1 is a speed-up), to a relative 1e-6."""
    base = {k: float(getattr(getattr(timer.cfg, k.split(".")[0]), k.split(".")[1]))
            for k in SCALED_TIMES}

    def run(f):
        """The result with every unit time scaled by ``f``."""
        # Keep every time at least 1 ps where the schema needs it > 0.
        return timer.result([(k, max(v * f, 0.001) if v > 0 else 0.0)
                             for k, v in base.items()])[0]

    good, good_r, bad = None, None, None
    f = 1.0
    r = run(f)
    if r.frame_time_ps <= target_ps:
        good, good_r = f, r
        while f < 1e6:
            f *= 2
            r = run(f)
            if r.frame_time_ps > target_ps:
                bad = f
                break
            good, good_r = f, r
        if bad is None:
            return Requirement(key, 1.0, good, good_r.frame_time_s, good_r.frame_bottleneck,
                               _memory(good_r), "met at any factor searched")
    else:
        bad = f
        while f > 1e-6:
            f /= 2
            r = run(f)
            if r.frame_time_ps <= target_ps:
                good, good_r = f, r
                break
            bad = f
        if good is None:
            return Requirement(key, 1.0, None, r.frame_time_s, r.frame_bottleneck,
                               _memory(r), "cannot: every time at a millionth is too slow")
    while bad - good > 1e-6 * good:
        mid = (good + bad) / 2
        r = run(mid)
        if r.frame_time_ps <= target_ps:
            good, good_r = mid, r
        else:
            bad = mid
    times = ", ".join(f"{k} {v * good:.4g}" for k, v in base.items() if v > 0)
    return Requirement(key, 1.0, round(good, 6), good_r.frame_time_s, good_r.frame_bottleneck,
                       _memory(good_r), f"every unit time x {good:.4g}: {times} ns")


def requirements(cfg: MachineConfig, scene: SceneConfig | None = None, *, fps: float,
                 knobs: tuple[str, ...] = DEFAULT_KNOBS, source: str = "(scene)",
                 base_dir: Path | None = None) -> NeedReport:
    """What ``cfg`` needs to render ``scene`` (standard view when None) at ``fps``."""
    from ..geometry.view import resolve_geometry
    from ..machine.dispatch import ray_stream
    from ..tiers.dispatch import run_tier
    from ..machine.timing import machine_timing
    check_fps(fps)
    for k in knobs:
        if k not in KNOBS:
            raise InputError(f"unknown knob; known: {', '.join(KNOBS)}", source="--knob",
                             value=k)
    geom = resolve_geometry(cfg, scene, source, base_dir)
    stream = ray_stream(cfg, geom)
    target_ps = int(1e12 / fps)
    base = run_tier("auto", machine_timing(cfg), stream)
    # The stream does not depend on any knob (pvm.count deals the same rays).
    timer = _Timer(cfg, stream)
    reqs = []
    for k in knobs:
        kind, least = KNOBS[k]
        solve = {"time": lambda: _solve_time(timer, k, least, target_ps),
                 "count": lambda: _solve_count(timer, k, target_ps),
                 "scale": lambda: _solve_scale(timer, k, target_ps)}[kind]
        reqs.append(solve())
    planes = 1 if cfg.rdp.dispatch == "beams" else cfg.volume.n
    samples = (geom.dims[0] * geom.dims[1] * geom.dims[2] if cfg.rdp.dispatch == "beams"
               else stream.dispatched * planes)
    return NeedReport(fps=fps, target_frame_s=target_ps * 1e-12, frame_time_s=base.frame_time_s,
                      bottleneck=base.frame_bottleneck, rays_dispatched=stream.dispatched,
                      samples_per_frame=int(samples), memory_bytes=_memory(base),
                      requirements=tuple(reqs))
