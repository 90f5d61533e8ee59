"""Readable text of numbers and of one timing result (no I/O: returns strings).

:func:`fmt_num` writes a value for a tick, a label or a table cell;
:func:`fmt_time` a time with the unit a person would pick; :func:`timing_summary`
the lines ``dse simulate`` prints for one result."""

from __future__ import annotations

import math

from ..config.machine import MachineConfig
from ..cost import COST_KEYS
from ..tiers.result import TimingResult

__all__ = ["timing_summary", "fmt_time", "fmt_num"]


def fmt_time(seconds: float) -> str:
    """A time in seconds with a unit a person would pick (s, ms, us, ns), 6 significant digits."""
    a = abs(seconds)
    if a >= 1:
        return f"{seconds:.6g} s"
    if a >= 1e-3:
        return f"{seconds * 1e3:.6g} ms"
    if a >= 1e-6:
        return f"{seconds * 1e6:.6g} us"
    return f"{seconds * 1e9:.6g} ns"


def fmt_num(v, digits: int = 4) -> str:
    """A short, exact-enough value for a tick or a cell: booleans as ``true``/``false``,
    ints as they are (with thousands separators from 10,000), whole floats below a
    million as ints, other floats to ``digits`` significant digits, anything else as
    ``str``."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return f"{v:,}" if abs(v) >= 10000 else str(v)
    if isinstance(v, float):
        if v == 0 or not math.isfinite(v):
            return f"{v:g}"
        if v.is_integer() and abs(v) < 1e6:
            return str(int(v))
        return f"{v:.{digits}g}"
    return str(v)


def timing_summary(cfg: MachineConfig, r: TimingResult) -> str:
    """A few lines on the result ``r`` of machine ``cfg``: the machine, the tier, the
    frame time and rate, the rays, the latency, the initiation interval, the
    bottleneck, each unit's utilisation, the volume memory and part counts, the
    volume load and the wall time."""
    j = r.to_json()
    fps = j["frames_per_s"]
    lines = [
        f"machine {cfg.name}: n = {cfg.volume.n}, {cfg.screen.width}x{cfg.screen.height} screen, "
        f"{cfg.memory.cycle_ns:g} ns memory cycle, {cfg.vmu_nodes} VMU nodes, "
        f"{cfg.vmu.interpolation}, culling {'on' if cfg.rdp.culling else 'off'}",
        f"fidelity:            {r.fidelity}" + (f" ({r.why})" if r.why else ""),
        f"frame time:          {fmt_time(r.frame_time_s)}"
        + (f"  ({fps:.4g} frames/s)" if fps else ""),
        f"rays:                {r.rays_dispatched:,} dispatched of {r.rays_total:,} pixels "
        f"({r.rays_total - r.rays_dispatched:,} culled)",
        f"latency per ray:     {fmt_time(j['latency_s'])} through the empty pipeline "
        "(one ray alone, RDP to SP)"
        + (f"; mean under load {fmt_time(j['ray_latency_mean_s'])}, "
           f"max {fmt_time(j['ray_latency_max_s'])} (queueing included)"
           if j.get("ray_latency_mean_s") is not None else ""),
        f"initiation interval: {fmt_time(j['initiation_interval_s'])}",
        f"bottleneck:          {r.bottleneck}",
        "utilisation:         " + ", ".join(f"{k} {v:.1%}" for k, v in j["utilization"].items()),
    ]
    if j.get("memory_bytes") is not None:
        cost = j.get("cost") or {}
        parts = ", ".join(f"{k} {v:,}" for k, v in sorted(cost.items())
                          if isinstance(v, (int, float)) and k != "memory_bytes"
                          and k not in COST_KEYS)
        lines.append(f"volume memory:       {j['memory_bytes']:,} bytes"
                     f" ({j['memory_bytes'] / 2**20:,.0f} MiB)" + (f"; {parts}" if parts else ""))
    priced = _priced(j)
    if priced:
        lines.append(f"what it costs:       {priced}")
    if r.load_ps:
        lines.append(f"volume load:         {fmt_time(j['load_s'])}")
    lines.append(f"wall time:           {r.wall_s:.3f} s")
    return "\n".join(lines)


def _priced(j: dict) -> str:
    """What the design costs on its parts, in one line (docs/cost.md); "" without parts."""
    cost = j.get("cost") or {}
    if cost.get("price_usd") is None:
        return ""
    out = []
    if cost.get("memory_chips") is not None:
        out.append(f"{cost['memory_chips']:,} memory chips")
    if cost.get("logic_devices") is not None:
        out.append(f"{cost['logic_devices']:,} FPGAs")
    out.append(f"{j['power_w']:.4g} W, {j['energy_j']:.4g} J a frame "
               f"({j['memory_reads']:,} bank reads)")
    out.append(f"${cost['price_usd']:,.2f} ({cost['price_year']} prices)")
    return ", ".join(out)
