"""One frame of the twin in Amaranth's simulator: the image, the frame's clocks and the
counters, read through the top module's ports at the frame's end; and the Verilog.

Time: clock k's handshakes complete at edge k + 1.  The frame's clock 0 is the RDP's
first (``started``; the clocks before are its pipeline's start-up, ``fill_clocks``), its
end the first clock in which ``done`` is high: the scan has ended and every ray sent is
stored (the event model's frame: the larger of the last pixel stored and the RDP's last
pixel tested).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["RtlFrame", "simulate_frame", "verilog", "read_counters"]


@dataclass
class RtlFrame:
    """One simulated frame (:func:`simulate_frame`).

    cycles: the frame's clocks (the hardware's count);  rays: rays the RDP sent
    units: per unit its counters (``counters.UNIT_FIELDS``);  fifos: per FIFO
    {"max_occupancy"};  fill_clocks: clocks from reset to the frame's clock 0
    wall_s: the simulation's wall time;  sim_cycles: clocks simulated
    traces: the frame clock of every ray sent (``rdp_out``) and pixel stored (``store``)
    """
    cycles: int
    image_words: np.ndarray          # (h, w, 3) VCP words
    rays: int
    units: dict
    fifos: dict
    fill_clocks: int
    wall_s: float
    sim_cycles: int
    traces: dict = field(default_factory=dict)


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


def read_counters(names, values) -> tuple:
    """(cycles, units, fifos) from the counter port's ``names`` and their ``values``."""
    units, fifos, cycles = {}, {}, None
    for name, v in zip(names, values):
        if name == "cycles":
            cycles = int(v)
            continue
        what, f = name.split(".")
        if f == "max_occupancy":
            fifos[what] = {"max_occupancy": int(v)}
        else:
            units.setdefault(what, {})[f] = int(v)
    return cycles, units, fifos


def _limit(p) -> int:
    """A bound on the clocks of a frame of the twin ``p`` (its slowest unit on every
    pixel, plus start-up and drain)."""
    c = p.clocks
    per_pixel = (c.pixel_test + c.ray_setup + c.span_setup + c.rdp_extra
                 + p.passes * p.reads * c.memory_cycle + p.passes * c.lut_latency
                 + p.passes * c.vcp_node_latency + c.sp_pixel)
    return p.width * p.height * per_pixel + 64 * (p.levels + 2) * (c.vcp_node_latency + 8) + 256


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
    limit = max_cycles or _limit(p)
    tr = {"rdp_out": [], "store": []}
    state = {}
    pixels = p.width * p.height
    rdp_o = top.rdp.o

    async def bench(ctx):
        """Run until ``done``, recording the frame clock of every ray sent and pixel
        stored; then read the counters and the screen memory."""
        k = 0
        start = None
        while k < limit:
            if start is None and ctx.get(top.rdp.started):
                start = k
            if ctx.get(top.done):
                break
            if start is not None:
                if ctx.get(rdp_o.valid) and ctx.get(rdp_o.ready):
                    tr["rdp_out"].append(k - start)
                if ctx.get(top.sp.store):
                    tr["store"].append(k - start)
            await ctx.tick()
            k += 1
        state["k"], state["start"] = k, start
        state["done"] = bool(ctx.get(top.done))
        vals = []
        for i in range(len(top.counter_names)):
            ctx.set(top.ctr_sel, i)
            vals.append(ctx.get(top.ctr_data))
        state["counters"] = vals
        state["screen"] = [ctx.get(top.sp.screen.data[i]) for i in range(pixels)]

    sim.add_testbench(bench)
    t0 = time.perf_counter()
    if vcd:
        with sim.write_vcd(vcd):
            sim.run()
    else:
        sim.run()
    wall = time.perf_counter() - t0
    if not state.get("done"):
        raise RuntimeError(f"the twin did not finish its frame in {limit} clocks")
    cycles, units, fifos = read_counters(top.counter_names, state["counters"])
    b = p.bits
    mask = (1 << b) - 1
    words = np.array(state["screen"], dtype=np.int64)
    img = np.stack([(words >> (c * b)) & mask for c in range(3)], axis=1)
    return RtlFrame(cycles=cycles, image_words=img.reshape(p.height, p.width, 3),
                    rays=units["rdp"]["rays_out"], units=units, fifos=fifos,
                    fill_clocks=int(state["start"]), wall_s=wall, sim_cycles=state["k"],
                    traces=tr)
