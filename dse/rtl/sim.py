"""One frame of the twin in Amaranth's simulator: the image, the frame's clocks and the
counters, read through the top module's ports at the frame's end; and the Verilog.

Time: clock k's handshakes complete at edge k + 1.  A frame begins with ``start``; its
clock 0 is the RDP sequencer's first (``started``; the clocks from ``start`` are the RDP's
start-up, ``fill_clocks``: its pipeline filling, and with culling by spans its pre-pass
over the screen that fills the span table), its end the first clock in which ``done`` is
high: the scan has ended and every ray sent is
stored (the event model's frame: the larger of the last pixel stored and the RDP's last
pixel tested).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

__all__ = ["RtlFrame", "simulate_frame", "simulate_frames", "verilog", "read_counters"]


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


def _convert(top, name: str) -> str:
    """``top`` as Verilog module ``name`` (Amaranth's back end, with its built-in Yosys),
    the source locations Amaranth writes (``(* src = "file:line" *)``) made relative to
    the project, so the text does not depend on where the project is installed."""
    from pathlib import Path

    from amaranth.back import verilog as back
    text = back.convert(top, name=name, ports=None)
    root = str(Path(__file__).resolve().parents[2]) + "/"
    return text.replace(f'(* src = "{root}', '(* src = "')


def verilog(p) -> str:
    """The machine as Verilog (:func:`_convert`), top module ``machine``."""
    from .params import design_params
    from .top import Machine
    return _convert(Machine(design_params(p)), "machine")


#: The Verilog module :func:`shell_verilog` gives (synthesised as the top).
SHELL_TOP = "machine_top"


def shell_verilog(p) -> str:
    """The machine behind its host bus (``dse.rtl.shell.Shell``) as Verilog, top module
    :data:`SHELL_TOP`: what is synthesised and placed, the pins a board would give it.
    Its submodule ``machine`` is the design :func:`verilog` gives."""
    from .params import design_params
    from .shell import Shell
    from .top import Machine
    return _convert(Shell(Machine(design_params(p))), SHELL_TOP)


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
    """One frame of the twin ``p`` (``params.RtlParams``: the design and its view) in
    Amaranth's simulator (:func:`simulate_frames` with one view)."""
    return simulate_frames(p, [p], max_cycles, vcd)[0]


def simulate_frames(p, views, max_cycles: int | None = None, vcd: str | None = None) -> list:
    """Run the frames of ``views`` (``params.RtlParams`` of the same design as ``p``,
    each with its scene) back to back on one elaboration of the design
    (``params.design_params(p)``: nothing of any view is built in) and return each
    frame's :class:`RtlFrame`.  Before each frame the testbench, as the SCU, writes the
    banks' and tables' words that differ from what they hold through the load ports, sets
    the camera and the volume's edges on their ports and pulses ``start``.  ``max_cycles``:
    the limit per frame (default: a bound from the screen and the units' times); ``vcd``:
    a file to write the waveforms to.  Raises RuntimeError when a frame does not finish
    within the limit."""
    from amaranth.sim import Simulator

    from .params import design_params, view_loads
    from .top import Machine

    # The memories start as the first view's load leaves them (the design's start empty:
    # verilog()); the other views are loaded through the ports.
    first = dataclasses.replace(design_params(p), lut=views[0].lut, banks=views[0].banks,
                                dims=views[0].dims, split=views[0].split)
    top = Machine(first)
    sim = Simulator(top)
    sim.add_clock(1e-8)
    limit = max_cycles or _limit(p)
    loads = [view_loads(v) for v in views]
    results = []
    pixels = p.width * p.height
    rdp_o = top.rdp.o

    async def load(ctx, port, held, items):
        """Write the words of ``items`` ([(unit, words)]) that differ from ``held``
        through the load port ``port`` (prefix of its signals), one a clock."""
        en, sel, addr, dat = (getattr(top, f"{port}_{x}") for x in
                              ("load_en", "load_sel", "load_addr", "load_data"))
        for unit, words in items:
            old = held.setdefault(unit, {})
            for a, w in enumerate(words):
                if old.get(a, 0) != w:
                    ctx.set(en, 1)
                    ctx.set(sel, unit)
                    ctx.set(addr, a)
                    ctx.set(dat, w)
                    await ctx.tick()
                    old[a] = w
        ctx.set(en, 0)

    async def frame(ctx, view):
        """Load ``view``, start the frame and run it to ``done``; its counters, screen
        and the frame clock of every ray sent and pixel stored."""
        for k, w in enumerate(view["cam"]):
            ctx.set(top.cam[k], w)
        for k, w in enumerate(view["dims"]):
            ctx.set(top.dims[k], w)
        ctx.set(top.start, 1)
        await ctx.tick()
        ctx.set(top.start, 0)
        tr = {"rdp_out": [], "store": []}
        k, start = 0, None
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
        if not ctx.get(top.done):
            raise RuntimeError(f"the twin did not finish its frame in {limit} clocks")
        vals = []
        for i in range(len(top.counter_names)):
            ctx.set(top.ctr_sel, i)
            vals.append(ctx.get(top.ctr_data))
        b3 = 3 * p.bits
        parity = len(results) % 2 == 0          # toggled by each start, from 0
        screen = [w & ((1 << b3) - 1) if (w >> b3) == parity else 0
                  for w in (ctx.get(top.sp.screen.data[i]) for i in range(pixels))]
        return {"k": k, "start": start, "counters": vals, "screen": screen, "traces": tr}

    async def bench(ctx):
        """Every view in turn: its loads, then its frame."""
        banks = {u: dict(enumerate(w)) for u, w in loads[0]["banks"]}
        tables = {u: dict(enumerate(w)) for u, w in loads[0]["tables"]}
        for view in loads:
            await load(ctx, "vol", banks, view["banks"])
            await load(ctx, "tab", tables, view["tables"])
            t0 = time.perf_counter()
            st = await frame(ctx, view)
            st["wall"] = time.perf_counter() - t0
            results.append(st)

    sim.add_testbench(bench)
    if vcd:
        with sim.write_vcd(vcd):
            sim.run()
    else:
        sim.run()
    return [_frame(p, top.counter_names, st) for st in results]


def _frame(p, names, st) -> RtlFrame:
    """The :class:`RtlFrame` of one frame's testbench state ``st``."""
    cycles, units, fifos = read_counters(names, st["counters"])
    b = p.bits
    mask = (1 << b) - 1
    words = np.array(st["screen"], dtype=np.int64)
    img = np.stack([(words >> (c * b)) & mask for c in range(3)], axis=1)
    return RtlFrame(cycles=cycles, image_words=img.reshape(p.height, p.width, 3),
                    rays=units["rdp"]["rays_out"], units=units, fifos=fifos,
                    fill_clocks=int(st["start"]), wall_s=st["wall"], sim_cycles=st["k"],
                    traces=st["traces"])
