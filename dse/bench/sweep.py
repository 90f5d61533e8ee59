"""Benchmark: a 10,000-point analytic timing sweep, storage included, and its memory.

    python -m dse.bench.sweep                   # 1,000, 10,000 and 30,000 points
    python -m dse.bench.sweep --sizes 1000,10000 --jobs 1
    python -m dse.bench.sweep --sizes 10000 --fidelity vector

Each size runs in a fresh process (so peak RSS belongs to that size alone) and
reports: total wall time of ``run_sweep`` (loading, expanding and validating
every point, running them, committing one transaction per point), the part
spent planning, the time per point, the sweep process's peak RSS and the
largest worker's, and the database size.  Then the same sweep is rerun on its
finished store (everything skipped), which is what a resume costs.

Memory is bounded by the chunks in flight (``executor.capacity`` chunks of at
most ``MAX_CHUNK`` points), not by the sweep: it rises while chunks grow to
their full size (the first few thousand points) and is flat after that.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["sweep_text", "measure", "main"]


def sweep_text(points: int, fidelity: str = "analytic") -> str:
    """A grid of ``points`` (a multiple of 100) timing points on the standard view."""
    if points % 100 or points < 100:
        raise SystemExit("--points and --compare must be multiples of 100 (>= 100)")
    return (f"name: bench-{points}\n"
            "design: grid\n"
            "axes:\n"
            f"  memory.cycle_ns: {{from: 25, to: 190, steps: {points // 100}}}\n"
            "  vcp.node_latency_ns: {from: 20, to: 320, steps: 10, scale: log}\n"
            "  vcp.node_pipeline_stages: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
            f"fidelity: {fidelity}\n")


def _rss_mb(who: int) -> float:
    """Peak resident set size of ``who`` (RUSAGE_SELF or RUSAGE_CHILDREN), in MB."""
    return resource.getrusage(who).ru_maxrss / 1024.0   # Linux reports KiB


def measure(points: int, jobs: int | None, folder: Path, fidelity: str = "analytic") -> dict:
    """Run one sweep of ``points`` in this process and return its figures."""
    from dse.sweep.run import run_sweep
    path = folder / f"bench-{points}.yaml"
    path.write_text(sweep_text(points, fidelity))
    out = folder / f"out-{points}"
    t0 = time.perf_counter()
    s = run_sweep(path, out, jobs=jobs, progress=False)
    wall = time.perf_counter() - t0
    t1 = time.perf_counter()
    again = run_sweep(path, out, jobs=jobs, progress=False)
    resume = time.perf_counter() - t1
    assert s.stored_done == points and again.ran == 0, (s, again)
    return {"points": points, "executor": s.executor, "wall_s": wall, "plan_s": s.plan_s,
            "per_point_ms": 1e3 * wall / points, "points_per_s": points / wall,
            "main_peak_rss_mb": _rss_mb(resource.RUSAGE_SELF),
            "worker_peak_rss_mb": _rss_mb(resource.RUSAGE_CHILDREN),
            "db_mb": s.db_path.stat().st_size / 2**20, "resume_s": resume}


def _child(points: int, jobs: int | None, fidelity: str) -> dict:
    """``measure`` run in a fresh process (so its peak RSS is that size's alone)."""
    cmd = [sys.executable, "-m", "dse.bench.sweep", "--child", str(points), "--fidelity",
           fidelity]
    if jobs is not None:
        cmd += ["--jobs", str(jobs)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    """The benchmark's command line (``--help``); prints the table and the target's
    verdict, exit status 0."""
    p = argparse.ArgumentParser(prog="python -m dse.bench.sweep", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sizes", default="1000,10000,30000",
                   help="comma-separated sweep sizes (multiples of 100); the target is checked "
                        "on 10,000 points when listed, else on the largest")
    p.add_argument("--jobs", type=int, default=None, help="worker processes (default: cores)")
    p.add_argument("--fidelity", default="analytic", help="the tier (default: analytic)")
    p.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.child is not None:
        with tempfile.TemporaryDirectory(prefix="dse-bench-sweep-") as tmp:
            print(json.dumps(measure(args.child, args.jobs, Path(tmp), args.fidelity)))
        return 0
    sizes = [int(x) for x in args.sizes.split(",") if x.strip()]
    rows = [_child(n, args.jobs, args.fidelity) for n in sizes]
    print(f"{args.fidelity} timing sweep, storage included ({os.cpu_count()} cores, "
          f"{rows[-1]['executor']}; load average {os.getloadavg()[0]:.1f})")
    print(f"{'points':>8} {'wall s':>8} {'plan s':>8} {'ms/point':>9} {'points/s':>9} "
          f"{'main RSS MB':>12} {'worker RSS MB':>14} {'db MB':>7} {'resume s':>9}")
    for r in rows:
        print(f"{r['points']:>8} {r['wall_s']:>8.2f} {r['plan_s']:>8.2f} "
              f"{r['per_point_ms']:>9.3f} {r['points_per_s']:>9.0f} "
              f"{r['main_peak_rss_mb']:>12.1f} {r['worker_peak_rss_mb']:>14.1f} "
              f"{r['db_mb']:>7.1f} {r['resume_s']:>9.2f}")
    for a, b in zip(rows, rows[1:]):
        growth = b["main_peak_rss_mb"] - a["main_peak_rss_mb"]
        print(f"main-process peak RSS {a['points']:,} -> {b['points']:,} points: "
              f"{growth:+.1f} MB ({growth * 1024 / (b['points'] - a['points']):+.2f} KiB per "
              "extra point)")
    target = next((r for r in rows if r["points"] == 10_000), rows[-1])
    met = target["wall_s"] <= 60 and target["per_point_ms"] <= 5
    print(f"target: {target['points']:,} points in <= 60 s, <= 5 ms per point: "
          f"{'met' if met else 'MISSED'} ({target['wall_s']:.2f} s, "
          f"{target['per_point_ms']:.3f} ms per point)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
