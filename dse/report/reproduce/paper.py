"""The paper's published figures and the reproduction's grid (plain constants).

The lowest layer of the reproduction: :mod:`dse.report.reproduce.run` (the
computation) and :mod:`dse.report.reproduce.compose` (the report) both read
these, so neither needs the other's module; the figures' reference lines, the
sweep report's 25 ms count and the peers' table read them too.  This is the
only module that writes the paper's numbers.  Akashi et al. give 1/4 Mpixel
at one pixel per 100 ns memory cycle, 25 ms per frame.
"""

from __future__ import annotations

__all__ = ["CYCLES_NS", "SIZES_N", "FINE_CYCLES_NS", "PAPER_FRAME_S", "PAPER_PIXELS"]

#: The n x memory-cycle table's memory cycles (ns) and volume sizes.
CYCLES_NS = (25, 50, 100, 150, 190)
SIZES_N = (64, 128, 256, 512)
#: The figures' memory cycles: every 5 ns from 25 to 190.
FINE_CYCLES_NS = tuple(range(25, 191, 5))
#: The paper's frame time (s) and its pixel count (1/4 Mpixel, read as 250,000).
PAPER_FRAME_S = 25e-3
PAPER_PIXELS = 250_000
