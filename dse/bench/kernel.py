"""Benchmark: dse.sim against SimPy on the same tandem-pipeline model.

The model: a source process puts *n_jobs* jobs into the first of *stages*
bounded stores (capacity 2); each store is served by one process that gets a
job, waits a service time (3, 5, 4, 7, 2 units, cycled) and puts the job into
the next store (the last one unbounded).  It is written once against the API
subset both kernels share and run on each.

Events are counted the same way on both kernels: the number of events
processed, i.e. whose callbacks were run.  SimPy processes every event it
schedules by one heap pop, so its count is the number of sequence numbers it
handed out (``next(env._eid)``) minus the entries still queued (none after a
full run).  dse.sim counts each processed event in
``Environment.events_processed``, whether the loop popped it or its fast
path handled it.  The two counts must be equal (the kernels process the same
events in the same order); ``compare_kernels`` checks that, and that both
runs end at the same time with the same sink order.

Wall time is ``time.perf_counter()`` around ``env.run()``, best of *repeats*
(the kernels take turns, so that a shared machine's load hits both alike).
Run ``python -m dse.bench.kernel`` for a table.
"""

from __future__ import annotations

import argparse
import platform
import time
from typing import Any

SERVICE = (3, 5, 4, 7, 2)
CAPACITY = 2


def pipeline(m: Any, n_jobs: int, stages: int = 5) -> tuple:
    """Build the pipeline on kernel module *m*; return (env, sink store)."""
    env = m.Environment()
    stores = [m.Store(env, capacity=CAPACITY) for _ in range(stages)]
    stores.append(m.Store(env))

    def source():
        for job in range(n_jobs):
            yield stores[0].put(job)

    def server(src, dst, service):
        while True:
            job = yield src.get()
            yield env.timeout(service)
            yield dst.put(job)

    env.process(source())
    for k in range(stages):
        env.process(server(stores[k], stores[k + 1], SERVICE[k % len(SERVICE)]))
    return env, stores[-1]


def _events(m: Any, env: Any) -> int:
    if hasattr(env, "events_processed"):
        return env.events_processed
    return next(env._eid) - len(env._queue)  # SimPy: scheduled minus pending


def _run_once(m: Any, n_jobs: int, stages: int) -> dict:
    env, sink = pipeline(m, n_jobs, stages)
    t0 = time.perf_counter()
    env.run()
    dt = time.perf_counter() - t0
    return {"events": _events(m, env), "seconds": dt, "end_time": env.now,
            "_order": list(sink.items)}


def compare_kernels(n_jobs: int = 20000, stages: int = 5, repeats: int = 3) -> dict:
    """Run the pipeline on SimPy and on dse.sim; return counts, times, ratio.

    Result: ``{"simpy": {...}, "dse.sim": {...}, "ratio": float, "model":
    {...}, "python": str}``, where each kernel's dict has ``events``,
    ``seconds`` (best of *repeats*), ``events_per_s`` and ``end_time``, and
    ``ratio`` is dse.sim's events/s over SimPy's.  Raises RuntimeError if the
    two kernels disagree on the event count or the result.
    """
    try:
        import simpy
    except ImportError as exc:  # simpy is a test/bench extra, not a dependency
        raise ImportError("compare_kernels needs simpy (pip install simpy)") from exc
    from dse import sim

    # Alternate the kernels so that both see the same machine load (the
    # machine may be shared); keep each kernel's best run.
    ref = got = None
    for _ in range(max(1, repeats)):
        r, g = _run_once(simpy, n_jobs, stages), _run_once(sim, n_jobs, stages)
        ref = r if ref is None or r["seconds"] < ref["seconds"] else ref
        got = g if got is None or g["seconds"] < got["seconds"] else got
    for k in (ref, got):
        k["events_per_s"] = k["events"] / k["seconds"]
    for key in ("events", "end_time", "_order"):
        if ref[key] != got[key]:
            raise RuntimeError(f"kernels disagree on {key.strip('_')}: "
                               f"simpy {ref[key]!r:.80} vs dse.sim {got[key]!r:.80}")
    del ref["_order"], got["_order"]
    return {
        "model": {"n_jobs": n_jobs, "stages": stages, "capacity": CAPACITY,
                  "service": [SERVICE[k % len(SERVICE)] for k in range(stages)]},
        "simpy": dict(ref, version=simpy.__version__),
        "dse.sim": got,
        "ratio": got["events_per_s"] / ref["events_per_s"],
        "python": f"{platform.python_implementation()} {platform.python_version()}",
    }


def main(argv: list | None = None) -> None:
    """Print a small table of the comparison."""
    ap = argparse.ArgumentParser(prog="python -m dse.bench.kernel", description=__doc__.split("\n")[0])
    ap.add_argument("--jobs", type=int, default=20000, help="jobs through the pipeline (default 20000)")
    ap.add_argument("--stages", type=int, default=5, help="pipeline stages (default 5)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per kernel; the best counts (default 3)")
    args = ap.parse_args(argv)
    r = compare_kernels(args.jobs, args.stages, args.repeats)
    m = r["model"]
    print(f"tandem pipeline: {m['n_jobs']} jobs, {m['stages']} stores of capacity "
          f"{m['capacity']}, service {m['service']}; {r['python']}, best of {args.repeats}")
    print(f"{'kernel':<14}{'events':>10}{'seconds':>10}{'events/s':>12}")
    for name in ("simpy", "dse.sim"):
        k = r[name]
        label = f"simpy {k['version']}" if name == "simpy" else name
        print(f"{label:<14}{k['events']:>10}{k['seconds']:>10.3f}{k['events_per_s']:>12,.0f}")
    print(f"ratio (dse.sim / simpy events/s): {r['ratio']:.2f}x")


if __name__ == "__main__":
    main()
