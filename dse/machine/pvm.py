"""The parallel volume memory: n VMU nodes read one voxel each per memory cycle.

All nodes work on the same ray at once, so the PVM's time per ray is the
memory cycles one node needs for it: ceil(n / nodes) planes, times 4 reads per
plane for the continuous model on single-ported banks (1 with split banks or
the discrete model).  The interval equals the latency (``timing.machine_timing``).
"""

from __future__ import annotations

from .stage import PipelinedStage

__all__ = ["Pvm"]


class Pvm(PipelinedStage):
    """The VMU nodes as one stage on the ray stream."""

    name = "pvm"
