"""The VCP tree: ceil(log_arity(nodes)) levels of compositing nodes, pipelined in depth.

Each level adds ``vcp.node_latency_ns`` to a ray's latency; the tree accepts a
new ray every ``node_latency / node_pipeline_stages`` (a level works on one ray
at a time unless its node is internally pipelined).
"""

from __future__ import annotations

from .stage import PipelinedStage

__all__ = ["Vcp"]


class Vcp(PipelinedStage):
    """The VCP tree as one pipelined stage."""

    name = "vcp"
