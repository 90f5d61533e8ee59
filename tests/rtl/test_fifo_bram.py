"""FIFOs of BRAM_MIN_DEPTH entries or more in block RAM: port for port and clock for
clock the register FIFO (random traffic), in the twin with the model's cycles, and mapped
to DP16KD blocks by Yosys."""

from __future__ import annotations

import random

import numpy as np
import pytest

from dse.rtl.fifo import BRAM_MIN_DEPTH, Fifo


def _trace(fifo, clocks: int, seed: int, p_valid: float, p_ready: float) -> list:
    """Per clock (i.ready, o.valid, o.payload or None, taken) of ``fifo`` under random traffic:
    the producer offers the next number with probability ``p_valid`` (holding an offer
    until it is taken), the consumer is ready with probability ``p_ready``, the two
    swapped every 40 clocks (so that the FIFO fills and empties)."""
    from amaranth.sim import Simulator
    rng = random.Random(seed)
    out = []

    async def bench(ctx):
        nxt, offering = 0, False
        for k in range(clocks):
            pv, pr = (p_valid, p_ready) if (k // 40) % 2 == 0 else (p_ready, p_valid)
            offering = offering or rng.random() < pv
            ready = rng.random() < pr
            ctx.set(fifo.i.valid, offering)
            ctx.set(fifo.i.payload, nxt)
            ctx.set(fifo.o.ready, ready)
            iready, ovalid = ctx.get(fifo.i.ready), ctx.get(fifo.o.valid)
            out.append((iready, ovalid, ctx.get(fifo.o.payload) if ovalid else None,
                        bool(ovalid and ready)))
            if offering and iready:
                nxt, offering = (nxt + 1) % 4096, False
            await ctx.tick()
    sim = Simulator(fifo)
    sim.add_clock(1e-6)
    sim.add_testbench(bench)
    sim.run()
    return out


@pytest.mark.parametrize("depth", [2, 5, 8])
@pytest.mark.parametrize("p_valid, p_ready", [(0.9, 0.3), (0.7, 0.5), (1.0, 0.0)])
def test_block_ram_fifo_is_the_register_fifo_clock_for_clock(depth, p_valid, p_ready):
    from amaranth import unsigned
    reg = _trace(Fifo(unsigned(12), depth, storage="registers"), 600, depth, p_valid, p_ready)
    bram = _trace(Fifo(unsigned(12), depth, storage="bram"), 600, depth, p_valid, p_ready)
    assert bram == reg
    # The traffic fills the FIFO (inputs refused) and empties it (outputs idle).
    assert not all(t[0] for t in reg) and not all(t[1] for t in reg)
    # Every number comes out once, in order.
    got = [t[2] for t in reg if t[3]]
    assert len(got) >= 7 * depth and got == list(range(len(got)))


def test_storage_by_depth():
    from amaranth import unsigned
    from amaranth.hdl import Fragment
    assert BRAM_MIN_DEPTH == 5
    four, five = Fifo(unsigned(8), 4), Fifo(unsigned(8), 5)
    assert not four.bram and five.bram
    for f in (four, five):
        Fragment.get(f, None)


def test_twin_with_deep_fifos_keeps_image_and_model_cycles(twin, model_clocks):
    from dse.rtl.sim import simulate_frame
    # Deep FIFOs (block RAM) between every unit, 3-stage VCP nodes and culling off so that
    # rays queue ahead of the PVM: the frame is the model's to the clock.
    cfg, scene, path, emu, p = twin("rtl-blobs", [
        ("volume.n", 8), ("screen.width", 8), ("screen.height", 8), ("rdp.culling", False),
        ("fifo.rdp_pvm", 8), ("fifo.pvm_lut", 6), ("fifo.lut_vcp", 16), ("fifo.vcp_sp", 5),
        ("vcp.node_pipeline_stages", 3), ("vcp.node_latency_ns", 150)])
    frame = simulate_frame(p)
    assert np.array_equal(frame.image_words, np.rint(emu.render().rgb * p.scale).astype(np.int64))
    assert frame.cycles == model_clocks(cfg, scene, path, frame)
    # The RDP sends a ray a clock and the PVM takes one every 2 (the 2-clock memory): the
    # 8-deep block-RAM FIFO between them fills beyond a register FIFO's 4 entries.
    assert frame.fifos["rdp->pvm"]["max_occupancy"] == 8


def test_a_deep_fifo_synthesises_to_block_ram(tmp_path):
    from amaranth import unsigned
    from amaranth.back import verilog
    from dse.rtl.synth import synthesize
    fifo = Fifo(unsigned(40), 16)
    text = verilog.convert(fifo, name="fifo", ports=None)
    r = synthesize(text, tmp_path, place_and_route=False, top="fifo")
    # 16 x 40 bits: DP16KD blocks (36 bits wide at most: 2 of them) beside two 40-bit
    # registers and the pointers, far from the register FIFO's 16 x 40 = 640 slot
    # flip-flops (measured: 182 against 653).
    assert r["total"]["brams"] == 2
    assert 80 <= r["total"]["ffs"] < 640 // 3
