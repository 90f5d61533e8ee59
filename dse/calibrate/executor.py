"""Log-probability evaluations through the sweep executors (local processes or Dask).

The sampler takes any ``map_fn(fn, items)``; this module turns a
:mod:`dse.sweep.executors` executor into one: each half-ensemble is cut into
as many chunks as the executor keeps in flight, and the results come back in
order, so the chain does not depend on the executor.  Worth it only for an
expensive tier (``event``): an analytic-tier evaluation costs tens of
microseconds, far less than sending it to another process.
"""

from __future__ import annotations

import contextlib
from typing import Callable, Iterator, Optional, Sequence

from ..errors import InputError

__all__ = ["executor_map", "eval_chunk"]


def eval_chunk(fn: Callable, rows: Sequence) -> list[float]:
    """Evaluate ``fn`` on each row (runs in a worker; module-level so it pickles)."""
    return [float(fn(r)) for r in rows]


@contextlib.contextmanager
def executor_map(jobs: int = 1, scheduler: Optional[str] = None) -> Iterator[Callable]:
    """A map function over the builtin map (jobs 1), a process pool or a Dask scheduler."""
    if jobs < 1:
        raise InputError("must be >= 1", source="--jobs", value=jobs)
    if jobs == 1 and scheduler is None:
        yield map
        return
    from ..sweep.executors import make_executor
    ex = make_executor(scheduler or "local", jobs, source="--scheduler")

    def map_fn(fn: Callable, items) -> list[float]:
        """``fn`` over ``items`` in order, cut into one chunk per executor slot."""
        rows = list(items)
        k = max(1, min(len(rows), ex.capacity))
        size = -(-len(rows) // k)
        futures = [ex.submit(eval_chunk, fn, rows[i:i + size]) for i in range(0, len(rows), size)]
        out: list[float] = []
        for fut in futures:
            out.extend(ex.result(fut))
        return out

    try:
        yield map_fn
    finally:
        ex.close()
