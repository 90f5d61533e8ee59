"""The load check: a 100,000-point analytic sweep through ``dse sweep --jobs 2``.

Its wall time, and the memory of the sweep process and its workers: the peak of their
summed resident set sizes (sampled with psutil every 0.1 s), the sum over the first and
last quarter of the run (flat memory: the second is not much above the first), and the
largest single process's peak RSS from ``getrusage(RUSAGE_CHILDREN)``.  The sweep
runs in a subprocess so that its memory is measured apart from this process's; its
rows are then counted in the store to check that every point was stored once.
"""

from __future__ import annotations

import resource
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ..io.shipped import models_dir

__all__ = ["SWEEP_100K", "POINTS", "grid_sweep", "load_sweep_check"]

#: The folder holding the ``dse`` package the sweep process must import (this tree's).
ROOT = Path(__file__).resolve().parents[2]


def grid_sweep(name: str, cycle_steps: int, latency_steps: int, model: Path | None = None
               ) -> str:
    """The text of an analytic grid sweep named ``name``: ``memory.cycle_ns`` (25 ... 190 ns
    in ``cycle_steps`` values) x ``vcp.node_latency_ns`` (20 ... 320 ns, ``latency_steps``
    values on a log scale) x ``vcp.node_pipeline_stages`` 1 ... 10, on 64 x 48 screens:
    ``cycle_steps * latency_steps * 10`` points.  ``model`` is
    the base model (None: the line is left out, so the built-in defaults)."""
    head = f"schema_version: 1\nname: {name}\n" + (f"model: {model}\n" if model else "")
    return head + f"""axes:
  memory.cycle_ns: {{from: 25, to: 190, steps: {cycle_steps}}}
  vcp.node_latency_ns: {{from: 20, to: 320, steps: {latency_steps}, scale: log}}
  vcp.node_pipeline_stages: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
derived:
  screen.width: 64
  screen.height: 48
fidelity: analytic
"""


#: 100 x 100 x 10 = 100,000 analytic points on small screens.
SWEEP_100K = grid_sweep("stress-100k", 100, 100, models_dir() / "akashi92.yaml")
POINTS = 100_000


def _tree_rss(proc) -> int:
    """Summed resident set size (bytes) of process ``proc`` and its children (0
    when it has gone)."""
    import psutil
    try:
        p = psutil.Process(proc.pid)
        procs = [p] + p.children(recursive=True)
    except psutil.Error:
        return 0
    total = 0
    for q in procs:
        try:
            total += q.memory_info().rss
        except psutil.Error:
            pass
    return total


def load_sweep_check(jobs: int = 2) -> dict:
    """Run the 100,000-point sweep with ``jobs`` worker processes into a temporary folder
    (``python -m dse sweep`` in a subprocess importing this tree's ``dse``): its exit
    status, the tail of its stderr, wall time and rate, the stored rows (all, distinct,
    done) and the memory figures of the module docstring, in bytes."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        f = tmp / "stress-100k.yaml"
        f.write_text(SWEEP_100K)
        out = tmp / "out"
        t0 = time.perf_counter()
        proc = subprocess.Popen([sys.executable, "-m", "dse", "sweep", str(f), "--out", str(out),
                                 "--quiet", "--jobs", str(jobs)],
                                cwd=ROOT if (ROOT / "dse").is_dir() else tmp,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        samples = []
        while proc.poll() is None:
            samples.append((time.perf_counter() - t0, _tree_rss(proc)))
            time.sleep(0.1)
        err = proc.stderr.read().decode(errors="replace")
        wall = time.perf_counter() - t0
        child_max_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        conn = sqlite3.connect(f"file:{out / 'results.sqlite'}?mode=ro", uri=True)
        try:
            n, distinct, done = conn.execute(
                "SELECT COUNT(*), COUNT(DISTINCT point_index), SUM(status = 'done') "
                "FROM points").fetchone()
        finally:
            conn.close()
    quarter = max(1, len(samples) // 4)
    first = max((s[1] for s in samples[:quarter]), default=0)
    last = max((s[1] for s in samples[-quarter:]), default=0)
    return {"points": POINTS, "jobs": jobs, "exit": proc.returncode, "stderr": err[-300:],
            "wall_s": round(wall, 2), "points_per_s": round(POINTS / wall, 1),
            "rows": n, "distinct_points": distinct, "done": done,
            "peak_rss_tree_bytes": max((s[1] for s in samples), default=0),
            "rss_first_quarter_bytes": first, "rss_last_quarter_bytes": last,
            "largest_process_peak_rss_bytes": child_max_kib * 1024,
            "rss_by_tenth_bytes": [max((s[1] for s in samples[k * len(samples) // 10:
                                                                (k + 1) * len(samples) // 10]),
                                       default=0) for k in range(10)],
            "rss_samples": len(samples)}
