"""The config's unit times in the twin's clock (``rtl.clock_ns``), and what the twin's
structure can realise.

Pure computation.  Every unit time of the machine config must be a whole number of
clocks (:func:`rtl_clocks` refuses the others, naming the key and the nearest valid
values) and at least what the twin's structure can do (refused, naming the minimum).
The twin then realises each time with structure (docs/rtl.md, "Unit times in clocks"):
wait states in the bank controllers for ``memory.cycle_ns``, an initiation interval in
the RDP's sequencer for ``rdp.pixel_test_ns``, ``rdp.ray_setup_ns`` and
``rdp.span_setup_ns``, an interval gate and delay registers around the LUT and the VCP
for their latencies and intervals, and the SP's store time for ``sp.pixel_ns``.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError

__all__ = ["RtlClocks", "rtl_clocks", "MIN_SPAN_SETUP_CLOCKS", "paced_unit"]

#: The RDP's feeder reads a row's span (one clock) and positions the row's first pixel
#: (the next), so a row's span set-up takes at least two clocks.
MIN_SPAN_SETUP_CLOCKS = 2


@dataclass(frozen=True)
class RtlClocks:
    """Unit times in clocks (all integers), from :func:`rtl_clocks`.

    clock_ps: one clock;  memory_cycle: a bank read (memory.cycle_ns = access_ns)
    pixel_test, ray_setup, span_setup: the RDP's per-pixel, per-ray and per-row times
    lut_pass, lut_latency: the LUT's interval per pass and its latency
    vcp_node_interval, vcp_node_latency: a VCP node's interval and latency (per level)
    sp_pixel: the SP's time per pixel
    rdp_extra: clocks the RDP idles before each ray it sends; never from a config (0):
    a deliberately broken twin for the tests that prove the comparison can fail
    """
    clock_ps: int
    memory_cycle: int = 1
    pixel_test: int = 1
    ray_setup: int = 1
    span_setup: int = MIN_SPAN_SETUP_CLOCKS
    lut_pass: int = 1
    lut_latency: int = 1
    vcp_node_interval: int = 1
    vcp_node_latency: int = 1
    sp_pixel: int = 1
    rdp_extra: int = 0


def _refuse(key: str, value, rule: str, fix: str | None = None):
    """Raise the InputError of a configuration the twin does not build."""
    raise InputError(rule, source="dse rtl", key=key, value=value, fix=fix)


def _clocks(key: str, ns: float, clock_ps: int, minimum: int = 0, multiple: int = 1) -> int:
    """``ns`` in clocks of ``clock_ps``; InputError unless it is a whole number of clocks,
    a multiple of ``multiple`` clocks, and at least ``minimum`` clocks."""
    from ..machine.timing import ns_to_ps
    ps = ns_to_ps(ns)
    step = clock_ps * multiple
    if ps % step:
        lo, hi = (ps // step) * step, (ps // step + 1) * step
        what = "clocks" if multiple == 1 else f"times {multiple} clocks"
        near = " or ".join(f"{v / 1000:g}" for v in (lo, hi) if v > 0)
        _refuse(key, ns, f"must be a whole number of {what} of rtl.clock_ns = "
                f"{clock_ps / 1000:g} ns for the twin; nearest valid values: {near} ns",
                f"--set {key}={hi / 1000:g}")
    k = ps // clock_ps
    if k < minimum:
        _refuse(key, ns, f"is {k} clocks; the twin's structure needs at least {minimum} "
                f"clocks ({minimum * clock_ps / 1000:g} ns at rtl.clock_ns = "
                f"{clock_ps / 1000:g} ns)", f"--set {key}={minimum * clock_ps / 1000:g}")
    return k


def rtl_clocks(cfg) -> RtlClocks:
    """The unit times of machine ``cfg`` in clocks of ``rtl.clock_ns``.  Raises
    InputError (exit 2) when the clock is unset, a time is not a whole number of clocks
    (naming the key and the nearest valid values), below what the twin's structure does
    (naming the minimum), or of a mechanism the twin does not build (refresh, the SP's
    frame filter, a volume load, an access time apart from the cycle)."""
    from ..machine.timing import ns_to_ps
    if cfg.rtl.clock_ns is None:
        _refuse("rtl.clock_ns", None, "must be set: the twin's clock, in which every unit "
                "time is a whole number of clocks", "--set rtl.clock_ns=50")
    clock_ps = ns_to_ps(cfg.rtl.clock_ns)
    if clock_ps < 1:
        _refuse("rtl.clock_ns", cfg.rtl.clock_ns, "must be at least 1 ps")
    m = cfg.memory
    for key, v in (("memory.refresh_ns", m.refresh_ns),
                   ("memory.refresh_interval_ns", m.refresh_interval_ns),
                   ("sp.frame_filter_ns", cfg.sp.frame_filter_ns)):
        if v:
            _refuse(key, v, "must be 0 for the twin (it builds no refresh and no frame filter)")
    for key, v in (("host.load_volume", cfg.host.load_volume),
                   ("host.reload_per_frame", cfg.host.reload_per_frame)):
        if v:
            _refuse(key, v, "must be false for the twin (its volume is resident)")
    mem = _clocks("memory.cycle_ns", m.cycle_ns, clock_ps, 1)
    if m.access_ns is not None and ns_to_ps(m.access_ns) != ns_to_ps(m.cycle_ns):
        _refuse("memory.access_ns", m.access_ns, "must equal memory.cycle_ns for the twin "
                "(its bank controller delivers a read at the end of its cycle)",
                f"--set memory.access_ns={m.cycle_ns:g}")
    r = cfg.rdp
    testing = r.culling and r.cull_mode == "pixels"
    spans = r.culling and r.cull_mode == "spans"
    pixel_test = _clocks("rdp.pixel_test_ns", r.pixel_test_ns, clock_ps, 1 if testing else 0)
    span_setup = _clocks("rdp.span_setup_ns", r.span_setup_ns, clock_ps,
                         MIN_SPAN_SETUP_CLOCKS if spans else 0)
    ray_setup = _clocks("rdp.ray_setup_ns", r.ray_setup_ns, clock_ps, 1)
    ls = cfg.lut.pipeline_stages
    lut_lat = _clocks("lut.latency_ns", cfg.lut.latency_ns, clock_ps, ls, multiple=ls)
    vs = cfg.vcp.node_pipeline_stages
    vcp_lat = _clocks("vcp.node_latency_ns", cfg.vcp.node_latency_ns, clock_ps, vs,
                      multiple=vs)
    sp = _clocks("sp.pixel_ns", cfg.sp.pixel_ns, clock_ps, 1)
    return RtlClocks(clock_ps=clock_ps, memory_cycle=mem, pixel_test=max(pixel_test, 1),
                     ray_setup=ray_setup, span_setup=max(span_setup, MIN_SPAN_SETUP_CLOCKS),
                     lut_pass=lut_lat // ls, lut_latency=lut_lat,
                     vcp_node_interval=vcp_lat // vs, vcp_node_latency=vcp_lat, sp_pixel=sp)


def paced_unit(interval: int, latency: int) -> tuple:
    """(interval, latency, capacity) of a pipelined unit in clocks: capacity
    ceil(latency / interval), the event model's rule (docs/machine-model.md)."""
    return interval, latency, -(-latency // interval)
