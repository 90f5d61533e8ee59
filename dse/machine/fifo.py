"""A bounded FIFO between two units, with the statistics the report needs.

Occupancy is measured without a per-event monitor: the time-integral of the
number of rays waiting equals the sum over rays of (time taken out - time put
in), so each side only adds ``now`` to a running sum.
"""

from __future__ import annotations

__all__ = ["Fifo"]


class Fifo:
    """A kernel Store of ``depth`` rays plus occupancy bookkeeping."""

    __slots__ = ("name", "depth", "store", "put_sum", "get_sum", "max_len", "count")

    def __init__(self, kernel, env, name: str, depth: int) -> None:
        self.name = name
        self.depth = depth
        self.store = kernel.Store(env, capacity=depth)
        self.put_sum = 0      # sum of the times rays entered
        self.get_sum = 0      # sum of the times rays left
        self.max_len = 0
        self.count = 0

    def mean_occupancy(self, horizon_ps: int) -> float:
        """Time-averaged rays waiting over [0, horizon]."""
        return (self.get_sum - self.put_sum) / horizon_ps if horizon_ps > 0 else 0.0
