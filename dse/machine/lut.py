"""The c/alpha look-up tables: one per voxel stream, all looked up in parallel.

For timing, the LUT stage takes ``lut.latency_ns`` per ray and accepts a new
ray every ``latency / pipeline_stages``.  Which of the Delta-d tables is used does
not change its timing.
"""

from __future__ import annotations

from .stage import PipelinedStage

__all__ = ["Lut"]


class Lut(PipelinedStage):
    """The LUT stage."""

    name = "lut"
