"""One small synthesis: the VCP tree of a 4-plane twin through Yosys synth_ecp5 (CI's
budget allows one; the whole machine at n = 4 ... 32 is in ``python -m dse.bench.rtl``)."""

from __future__ import annotations

from amaranth.back import verilog

from dse.rtl.synth import synthesize
from dse.rtl.vcp import Vcp


def test_vcp_of_four_planes_synthesises_with_its_registers(tmp_path, twin):
    *_, p = twin("rtl-parallel", [("volume.n", 4), ("screen.width", 4),
                                   ("screen.height", 4)])
    text = verilog.convert(Vcp(p), name="vcp")
    r = synthesize(text, tmp_path, place_and_route=False, top="vcp")
    t = r["total"]
    # Registers by hand: level 1 holds 2 nodes x 4 words x 8 bits + 4 pixel bits + valid
    # (69), the root 3 words (K; its alpha is unused) + 4 + 1 (29): 98 flip-flops, give or
    # take what Yosys merges.
    assert 90 <= t["ffs"] <= 110, t
    # 3 nodes x 4 products (8 x 8 bits): DSP blocks or LUT multipliers.
    assert t["dsps"] + t["luts"] // 50 >= 12, t
    assert t["brams"] == 0 and t["luts"] > 100


# A routed run's log, cut down to the lines the parser reads (nextpnr-ecp5's own format).
LOG_ROUTED = """Info: Device utilisation:
Info: 	          TRELLIS_IO:      99/    365    27%
Info: 	              DP16KD:      10/    208     4%
Info: 	          MULT18X18D:      37/    156    23%
Info: 	              ALU54B:       0/     78     0%
Info: 	          TRELLIS_FF:    2904/  83640     3%
Info: Max frequency for clock '$glbnet$clk$TRELLIS_IO_IN': 30.11 MHz (PASS at 25.00 MHz)
Info: Routing complete.
Info: Max frequency for clock '$glbnet$clk$TRELLIS_IO_IN': 29.78 MHz (PASS at 25.00 MHz)
"""


def test_nextpnr_log_gives_the_routed_fmax_and_the_utilisation():
    from dse.rtl.synth import parse_fmax, parse_utilisation
    assert parse_fmax(LOG_ROUTED) == (29.78, 30.11)
    # Before routing finished only the placer's estimate is there: no routed Fmax.
    cut = LOG_ROUTED.split("Info: Routing complete.")[0]
    assert parse_fmax(cut) == (None, 30.11)
    assert parse_fmax("") == (None, None)
    u = parse_utilisation(LOG_ROUTED)
    assert u == {"TRELLIS_IO": [99, 365], "DP16KD": [10, 208], "MULT18X18D": [37, 156],
                 "TRELLIS_FF": [2904, 83640]}          # unused cell types left out
