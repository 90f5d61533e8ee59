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


class LaneFifos:
    """The k copies of one FIFO (one per pipeline) seen as one, in the run's scan order.

    ``fifos``: the copies; ``lane`` and ``local``: for every ray of the run, its
    pipeline and its index among that pipeline's rays.  Any per-ray list a copy's
    store keeps (a tracing kernel's put and get times, for instance) reads through
    ``store`` merged into scan order, so a caller that knows one FIFO per unit
    sees every ray.
    """

    def __init__(self, name: str, fifos: list, lane, local) -> None:
        self.name = name
        self.fifos = fifos
        self.depth = fifos[0].depth
        self.store = _MergedStore(fifos, lane, local)

    @property
    def max_len(self) -> int:
        """The largest occupancy of any one copy."""
        return max(f.max_len for f in self.fifos)

    def mean_occupancy(self, horizon_ps: int) -> float:
        """Time-averaged rays waiting in all the copies together."""
        return sum(f.mean_occupancy(horizon_ps) for f in self.fifos)


class _MergedStore:
    """Per-ray lists of the copies' stores, merged into scan order on access."""

    def __init__(self, fifos, lane, local) -> None:
        self._stores = [f.store for f in fifos]
        self._lane = lane
        self._local = local

    def __getattr__(self, name: str):
        parts = [getattr(s, name) for s in self._stores]
        if not all(isinstance(p, list) for p in parts):
            raise AttributeError(f"{name!r} is not a per-ray list of the FIFO's copies")
        return [parts[p][m] for p, m in zip(self._lane, self._local)]
