"""One frame of the twin in Amaranth's simulator: the image, the cycle count, the units'
own cycle counts (measured from their handshakes), and the Verilog.

Time: clock k's handshakes complete at edge k + 1; the RDP's first pixel test starts at
edge 0.  ``cycles`` is the frame's end as the event model defines it: the larger of the
last pixel stored (its write's edge) and the RDP's end of scan (its last pixel tested).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["RtlFrame", "simulate_frame", "verilog", "structural_unit_cycles"]


@dataclass
class RtlFrame:
    """One simulated frame (:func:`simulate_frame`).

    cycles: the frame's end in clocks (the module docstring);  rays: rays the RDP sent
    unit_cycles: each unit's times measured from its handshakes (None where the frame
    shows none);  wall_s: the simulation's wall time;  sim_cycles: clocks simulated
    traces: the clock of every handshake, per stream (``rdp_out``, ``pvm_in`` ...)
    """
    cycles: int
    image_words: np.ndarray          # (h, w, 3) VCP words
    rays: int
    unit_cycles: dict                # measured from the handshakes
    wall_s: float
    sim_cycles: int
    traces: dict = field(default_factory=dict)


def structural_unit_cycles(p) -> dict:
    """The units' cycle counts of the twin ``p`` by construction (what the measurement must
    find): {unit: {"interval"/"latency"/...: clocks}}, the shape of
    ``RtlFrame.unit_cycles``."""
    from .rdp import RAY_SETUP_CYCLES, SPAN_SETUP_CYCLES, pixel_test_cycles
    from .vcp import tree_levels, vcp_interval_cycles, vcp_latency_cycles
    rdp = {"pixel_test": pixel_test_cycles(p), "ray_setup": RAY_SETUP_CYCLES}
    if p.spans:
        rdp["span_setup"] = SPAN_SETUP_CYCLES
    return {"rdp": rdp,
            "pvm": {"interval": p.passes * p.reads, "latency": p.passes * p.reads},
            "lut": {"interval": p.passes, "latency": p.passes},
            "vcp": {"interval": vcp_interval_cycles(p), "latency": vcp_latency_cycles(p),
                    "stages_per_level": p.vcp_stages, "levels": tree_levels(p),
                    "passes": p.passes},
            "sp": {"interval": 1, "latency": 1}}


def verilog(p) -> str:
    """The machine as Verilog (Amaranth's back end, with its built-in Yosys).  The source
    locations Amaranth writes (``(* src = "file:line" *)``) are made relative to the
    project, so the text does not depend on where the project is installed."""
    from pathlib import Path

    from amaranth.back import verilog as back
    from .top import Machine
    top = Machine(p)
    text = back.convert(top, name="machine", ports=None)
    root = str(Path(__file__).resolve().parents[2]) + "/"
    return text.replace(f'(* src = "{root}', '(* src = "')


def _min_or_none(xs):
    """The least of ``xs`` as an int, or None when there is none."""
    return int(min(xs)) if len(xs) else None


def _measure(p, tr) -> dict:
    """Unit cycle counts of the twin ``p`` from the handshake traces ``tr`` (the clock of
    each event, per stream): the shape of :func:`structural_unit_cycles`, None where the
    frame shows no instance (no culled pixel, say).  A unit's latency is the least clocks
    from an item's take to its leave; the RDP's pixel test the least gap between the
    starts of two pixels with no ray sent between."""
    struct = structural_unit_cycles(p)
    starts, sends = np.asarray(tr["pixel_start"]), np.asarray(tr["rdp_out"])
    # A pixel whose test was followed by the next pixel's with no ray sent between: T.
    culled = []
    si = 0
    for a, b in zip(starts[:-1], starts[1:]):
        while si < len(sends) and sends[si] < a:
            si += 1
        if not (si < len(sends) and sends[si] < b):
            culled.append(b - a)
    test = _min_or_none(culled)
    t_used = test if test is not None else struct["rdp"]["pixel_test"]
    # Each ray's send after its own pixel's test start: T + set-up (+ any wait).
    own = np.searchsorted(starts, sends, side="right") - 1
    setup = _min_or_none(sends + 1 - starts[own] - t_used) if len(sends) else None

    def lat(a, b):
        """The least clocks from an item's handshake on stream ``a`` to its handshake on
        ``b`` (None unless both saw the same items)."""
        x, y = np.asarray(tr[a]), np.asarray(tr[b])
        return _min_or_none(y - x) if len(x) and len(y) == len(x) else None

    rdp = {"pixel_test": test, "ray_setup": setup}
    if p.spans:
        # A row's span set-up: from its SPAN clock to the next row's, when no pixel of the
        # row is visited (an empty span).
        spans = np.asarray(tr["span_start"])
        empty = [b - a for a, b in zip(spans[:-1], spans[1:])
                 if not np.any((starts >= a) & (starts < b))]
        rdp["span_setup"] = _min_or_none(empty)
    return {"rdp": rdp,
            "pvm": {"latency": lat("pvm_in", "pvm_out")},
            "lut": {"latency": lat("lut_in", "lut_out")},
            "vcp": {"latency": lat("vcp_in", "vcp_out")},
            "sp": {"latency": lat("sp_in", "store")}}


def simulate_frame(p, max_cycles: int | None = None, vcd: str | None = None) -> RtlFrame:
    """Run one frame of the twin for ``p`` (``params.RtlParams``) in Amaranth's simulator
    and return its :class:`RtlFrame`.  ``max_cycles``: the limit (default: a bound from the
    screen and the units' times); ``vcd``: a file to write the waveforms to.  Raises
    RuntimeError when the frame does not finish within the limit."""
    from amaranth.sim import Simulator

    from .top import Machine

    top = Machine(p)
    sim = Simulator(top)
    sim.add_clock(1e-8)
    limit = max_cycles or (p.width * p.height * (p.frac_bits + 8 + p.passes * p.reads)
                           + 64 * (p.passes * p.reads + 8)
                           + 10 * (p.levels * p.vcp_stages + 16))
    tr = {k: [] for k in ("pixel_start", "span_start", "rdp_out", "pvm_in", "pvm_out",
                          "lut_in", "lut_out", "vcp_in", "vcp_out", "sp_in", "store")}
    state = {}
    streams = [("rdp_out", top.rdp.o), ("pvm_in", top.pvm.i), ("pvm_out", top.pvm.o),
               ("lut_in", top.lut.i), ("lut_out", top.lut.o), ("vcp_in", top.vcp.i),
               ("vcp_out", top.vcp.o), ("sp_in", top.sp.i)]
    pixels = p.width * p.height

    async def bench(ctx):
        """Record the clock of every handshake and flag until the scan has ended and every
        ray sent is stored, then read the screen memory."""
        k = 0
        scan_end = None
        while k < limit:
            if ctx.get(top.rdp.pixel_start):
                tr["pixel_start"].append(k)
            if p.spans and ctx.get(top.rdp.span_start):
                tr["span_start"].append(k)
            for name, s in streams:
                if ctx.get(s.valid) and ctx.get(s.ready):
                    tr[name].append(k)
            if ctx.get(top.sp.store):
                tr["store"].append(k)
            if scan_end is None and ctx.get(top.scan_end):
                scan_end = k
            if scan_end is not None and len(tr["store"]) == len(tr["rdp_out"]):
                break
            await ctx.tick()
            k += 1
        state["scan_end"] = scan_end
        state["k"] = k
        await ctx.tick()                      # the last write lands at this edge
        state["screen"] = [ctx.get(top.sp.screen.data[i]) for i in range(pixels)]

    sim.add_testbench(bench)
    t0 = time.perf_counter()
    if vcd:
        with sim.write_vcd(vcd):
            sim.run()
    else:
        sim.run()
    wall = time.perf_counter() - t0
    if state.get("scan_end") is None or len(tr["store"]) != len(tr["rdp_out"]):
        raise RuntimeError(f"the twin did not finish its frame in {limit} clocks")
    end = max(state["scan_end"], (tr["store"][-1] + 1) if tr["store"] else 0)
    b = p.bits
    mask = (1 << b) - 1
    words = np.array(state["screen"], dtype=np.int64)
    img = np.stack([(words >> (c * b)) & mask for c in range(3)], axis=1)
    return RtlFrame(cycles=int(end), image_words=img.reshape(p.height, p.width, 3),
                    rays=len(tr["rdp_out"]), unit_cycles=_measure(p, tr), wall_s=wall,
                    sim_cycles=state["k"], traces=tr)
