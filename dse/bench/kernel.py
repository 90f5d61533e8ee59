"""Benchmark: dse.sim against SimPy on the same models.

The tandem model: a source process puts *n_jobs* jobs into the first of *stages*
bounded stores (capacity 2); each store is served by one process that gets a
job, waits a service time (3, 5, 4, 7, 2 units, cycled) and puts the job into
the next store (the last one unbounded).  It is written once against the API
subset both kernels share and run on each.

Events are counted the same way on both kernels: the number of events
processed, i.e. whose callbacks were run.  SimPy processes every event it
schedules by one heap pop, so its count is the number of sequence numbers it
handed out (``next(env._eid)``) minus the entries queued (none after a
full run).  dse.sim counts each processed event in
``Environment.events_processed``.  The two counts must be equal (the kernels
process the same events in the same order); ``compare_kernels`` checks that,
and that both runs end at the same time with the same sink order.

``compare_kernels`` times ``env.run()`` with :data:`CLOCK` (the process's
CPU time), best of *repeats* (the kernels take turns, so that a shared
machine's load hits both alike).

``python -m dse.bench.kernel`` prints a table: the tandem pipeline, SimPy's
own examples (integer versions, ``dse.bench.simpy_examples``) and the
machine model, each on both kernels back to back, medians of several
alternating runs, each checked for identical results on both kernels; and
the event tier's 512 x 512 standard-view frame on dse.sim (in-process, and
the whole ``python -m dse simulate`` command).  docs/event-kernel.md,
"Measured speed", has the figures.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from typing import Any

SERVICE = (3, 5, 4, 7, 2)
# The clock of the kernel comparisons: CPU time of this process, which other
# jobs on a shared machine disturb far less than wall time (they take turns
# on the cores; the wall clock counts their turns, the CPU clock does not).
CLOCK = time.process_time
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
    t0 = CLOCK()
    env.run()
    dt = CLOCK() - t0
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


# ------------------------------------------------------------ more models

def _median(xs: list) -> float:
    return statistics.median(xs)


def _alternate(run_simpy, run_dse, repeats: int) -> tuple:
    """Run the two kernels back to back *repeats* times, alternating which
    goes first; return (simpy results, dse.sim results), each a list of
    (seconds, outcome)."""
    a, b = [], []
    for r in range(max(1, repeats)):
        if r % 2 == 0:
            a.append(run_simpy()); b.append(run_dse())
        else:
            b.append(run_dse()); a.append(run_simpy())
    return a, b


def _row(name: str, a: list, b: list, check: str) -> dict:
    """A table row from the (seconds, outcome) lists *a* (SimPy) and *b*
    (dse.sim): ``{"model", "simpy_s", "dse_sim_s", "ratio", "runs", "same"}``
    with medians and their ratio; RuntimeError naming *check* unless every
    outcome is the same."""
    outs = {repr(o) for _, o in a} | {repr(o) for _, o in b}
    if len(outs) != 1:
        raise RuntimeError(f"{name}: the kernels (or runs) disagree on {check}")
    ta, tb = _median([t for t, _ in a]), _median([t for t, _ in b])
    return {"model": name, "simpy_s": ta, "dse_sim_s": tb, "ratio": ta / tb,
            "runs": len(a), "same": check}


def bench_tandem(repeats: int, n_jobs: int = 20000, stages: int = 5) -> dict:
    """Time the tandem pipeline (*n_jobs*, *stages*) on both kernels,
    *repeats* alternating runs each; return the row (as :func:`_row`).
    RuntimeError unless the runs agree on events, end time and sink order."""
    import simpy

    from dse import sim

    def once(m):
        r = _run_once(m, n_jobs, stages)
        return r["seconds"], (r["events"], r["end_time"], r["_order"][:50])

    a, b = _alternate(lambda: once(simpy), lambda: once(sim), repeats)
    return _row(f"tandem pipeline ({n_jobs} jobs)", a, b, "events, end time and sink order")


def bench_examples(repeats: int, sdist_dir: str | None = None) -> list:
    """Time SimPy's own examples (integer versions, made bigger; ``print``
    only collects its arguments) on both kernels, *repeats* alternating
    runs each; return one row per example (as :func:`_row`).  The sdist is
    read from *sdist_dir*, or downloaded into the temporary folder.
    RuntimeError unless every run prints the same."""
    import tempfile
    from pathlib import Path

    import simpy

    from . import simpy_examples as se

    root = Path(sdist_dir) if sdist_dir else None
    if root is None:
        cache = Path(tempfile.gettempdir()) / f"dse-simpy-{simpy.__version__}"
        root = cache / f"simpy-{simpy.__version__}"
        if not (root / "docs" / "examples" / "code").is_dir():
            root = se.fetch_sdist(simpy.__version__, cache)
    rows = []
    for name, scale in se.EXAMPLES.items():
        over, times = se.BENCH[name]
        code = se.integer_version(se.example_source(root, name), scale, over,
                                  filename=f"{name}.py")

        def once(kernel, code=code, scale=scale, times=times):
            printed: list = []
            t0 = CLOCK()
            se.run_example(code, kernel, scale, printed, times)
            dt = CLOCK() - t0
            return dt, (len(printed), hash(repr(printed)))

        a, b = _alternate(lambda: once("simpy"), lambda: once("dse.sim"), repeats)
        what = ", ".join([f"time x{scale}"] * (scale > 1) + [f"{k}={v}" for k, v in over.items()]
                         + [f"{times} runs"] * (times > 1))
        rows.append(_row(f"{name} ({what})", a, b, "printed output"))
    return rows


def _machine_inputs(width: int):
    from dse.geometry.view import resolve_geometry
    from dse.machine.dispatch import ray_stream
    from dse.config import load_machine
    from dse.machine import machine_timing
    from dse.machine.raycost import for_stream
    from pathlib import Path

    model = Path(__file__).resolve().parents[2] / "models" / "akashi92.yaml"
    cfg = load_machine(model, [("screen.width", width), ("screen.height", width)])
    stream = ray_stream(cfg, resolve_geometry(cfg, None))
    return for_stream(machine_timing(cfg), stream), stream


def bench_machine(repeats: int, width: int = 128) -> dict:
    """Time the event tier's ``simulate_event`` of models/akashi92.yaml
    (standard view, *width* x *width* pixels) on both kernels, *repeats*
    alternating runs each; return the row (as :func:`_row`).  RuntimeError
    unless the frame time, unit statistics and FIFO occupancies agree."""
    import simpy

    from dse import sim
    from dse.tiers.event import simulate_event

    timing, stream = _machine_inputs(width)

    def once(m):
        t0 = CLOCK()
        r = simulate_event(timing, stream, kernel=m)
        dt = CLOCK() - t0
        return dt, (r.frame_time_ps, repr(r.units), repr(r.fifo_max_occupancy))

    a, b = _alternate(lambda: once(simpy), lambda: once(sim), repeats)
    return _row(f"machine model {width}x{width}", a, b, "frame time and unit statistics")


def bench_frame(repeats: int, width: int = 512) -> dict:
    """Time a standard-view frame (*width* x *width*) of the event tier on
    dse.sim: ``simulate_event`` in-process, and (at 512 only) the whole
    command ``python -m dse simulate models/akashi92.yaml --fidelity event
    --json``.  Return ``{"width", "events", "simulate_event_s",
    "simulate_event_cpu_s", "cli_s", "cli_cpu_s", "runs"}``: medians of
    *repeats* runs in seconds (wall and CPU; the command's None at other
    widths)."""
    import subprocess
    import sys
    from pathlib import Path

    from dse.tiers.event import simulate_event

    timing, stream = _machine_inputs(width)
    inproc, inproc_cpu = [], []
    for _ in range(max(1, repeats)):
        t0, c0 = time.perf_counter(), CLOCK()
        r = simulate_event(timing, stream)
        inproc.append(time.perf_counter() - t0)
        inproc_cpu.append(CLOCK() - c0)
    root = Path(__file__).resolve().parents[2]
    cli, cli_cpu = [], []
    if width == 512:
        cmd = [sys.executable, "-m", "dse", "simulate", str(root / "models" / "akashi92.yaml"),
               "--fidelity", "event", "--json"]
        for _ in range(max(1, repeats)):
            t0, c0 = time.perf_counter(), _children_cpu()
            subprocess.run(cmd, check=True, capture_output=True, cwd=root)
            cli.append(time.perf_counter() - t0)
            cli_cpu.append(_children_cpu() - c0)
    return {"width": width, "events": r.events, "simulate_event_s": _median(inproc),
            "simulate_event_cpu_s": _median(inproc_cpu),
            "cli_s": _median(cli) if cli else None,
            "cli_cpu_s": _median(cli_cpu) if cli else None, "runs": len(inproc)}


def _children_cpu() -> float:
    import resource
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def main(argv: list | None = None) -> None:
    """The command ``python -m dse.bench.kernel`` (options in *argv*, or
    sys.argv): print the comparison table and the frame timing."""
    ap = argparse.ArgumentParser(prog="python -m dse.bench.kernel", description=__doc__.split("\n")[0])
    ap.add_argument("--jobs", type=int, default=20000, help="jobs through the pipeline (default 20000)")
    ap.add_argument("--stages", type=int, default=5, help="pipeline stages (default 5)")
    ap.add_argument("--repeats", type=int, default=5,
                    help="alternating runs per kernel and model; the median counts (default 5)")
    ap.add_argument("--only", default="tandem,examples,machine,frame",
                    help="comma-separated parts to run: tandem, examples, machine, frame "
                         "(default all)")
    ap.add_argument("--machine-width", type=int, default=128,
                    help="screen width = height of the machine model run on both kernels (default 128)")
    ap.add_argument("--frame-width", type=int, default=512,
                    help="screen width = height of the dse.sim frame timing (default 512)")
    ap.add_argument("--simpy-sdist", default=None,
                    help="an unpacked SimPy sdist folder (default: pip download it into the temp folder)")
    args = ap.parse_args(argv)
    parts = set(args.only.split(","))
    import simpy
    print(f"dse.sim vs simpy {simpy.__version__}; {platform.python_implementation()} "
          f"{platform.python_version()}; medians of {args.repeats} alternating runs "
          f"(CPU seconds of the model run; ratio = simpy / dse.sim)")
    rows = []
    if "tandem" in parts:
        rows.append(bench_tandem(args.repeats, args.jobs, args.stages))
    if "examples" in parts:
        rows.extend(bench_examples(args.repeats, args.simpy_sdist))
    if "machine" in parts:
        rows.append(bench_machine(args.repeats, args.machine_width))
    if rows:
        print(f"{'model':<58}{'simpy s':>9}{'dse.sim s':>10}{'ratio':>7}")
        for r in rows:
            print(f"{r['model']:<58}{r['simpy_s']:>9.3f}{r['dse_sim_s']:>10.3f}{r['ratio']:>6.2f}x")
    if "frame" in parts:
        f = bench_frame(args.repeats, args.frame_width)
        print(f"event tier, standard view {f['width']}x{f['width']} on dse.sim, {f['events']} "
              f"events: simulate_event {f['simulate_event_s']:.2f} s wall, "
              f"{f['simulate_event_cpu_s']:.2f} s CPU")
        if f["cli_s"] is not None:
            print(f"  python -m dse simulate models/akashi92.yaml --fidelity event --json: "
                  f"{f['cli_s']:.2f} s wall, {f['cli_cpu_s']:.2f} s CPU (imports included)")


if __name__ == "__main__":
    main()
