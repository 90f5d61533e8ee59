"""Nothing lost: a sweep killed with SIGKILL at any moment, then rerun, gives the full table."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from dse.sweep.run import run_sweep

from conftest import ROOT
from test_sweep_common import table, write_sweep

#: 6,000 analytic points: long enough (about a second) to be killed mid-run.
SWEEP = """
name: kill-me
axes:
  memory.cycle_ns: {from: 25, to: 190, steps: 60}
  vcp.node_latency_ns: {from: 20, to: 320, steps: 10, scale: log}
  vcp.node_pipeline_stages: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
derived:
  screen.width: 64
  screen.height: 48
fidelity: analytic
"""
TOTAL = 6000


def _stored(db) -> int:
    try:
        conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=0.2)
        try:
            return conn.execute("SELECT COUNT(*) FROM points").fetchone()[0]
        finally:
            conn.close()
    except sqlite3.Error:       # not created yet, or its tables not yet
        return -1


def _children(pid: int) -> set[int]:
    """Processes whose parent is ``pid`` (Linux /proc)."""
    out = set()
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.add(int(entry))
    return out


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"   # a zombie has exited
    except OSError:
        return False


def _run_and_kill(path, out, at_rows: int, jobs: str) -> int:
    """Start ``dse sweep``, SIGKILL it once ``at_rows`` rows are stored; rows at the kill.

    Its worker processes must not outlive it.
    """
    db = out / "results.sqlite"
    proc = subprocess.Popen([sys.executable, "-m", "dse", "sweep", str(path), "--out", str(out),
                             "--quiet", "--jobs", jobs], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if db.exists() and (at_rows < 0 or _stored(db) >= at_rows):
                break
            time.sleep(0.002)
        workers = _children(proc.pid)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the sweep ended before it could be killed"
    until = time.monotonic() + 5
    while any(_alive(w) for w in workers) and time.monotonic() < until:
        time.sleep(0.05)    # workers notice their parent is gone within a poll interval
    assert not [w for w in workers if _alive(w)], "worker processes outlived the sweep"
    return _stored(db)


@pytest.mark.slow
def test_killed_and_rerun_sweep_equals_an_uninterrupted_run(tmp_path):
    path = write_sweep(tmp_path, SWEEP)
    reference = run_sweep(path, tmp_path / "reference", jobs=1, progress=False)
    assert reference.stored_done == TOTAL
    out = tmp_path / "killed"
    seen = []
    # While the plan is written, early in the run, and late in the run; in worker
    # processes and in-process.
    for at_rows, jobs in ((-1, "2"), (200, "2"), (3000, "1")):
        seen.append(_run_and_kill(path, out, at_rows, jobs))
    assert seen[1] < TOTAL and seen[2] < TOTAL
    assert seen == sorted(seen)            # committed points are never lost
    done = subprocess.run([sys.executable, "-m", "dse", "sweep", str(path), "--out", str(out),
                           "--quiet", "--resume"], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert f"{seen[2]} already stored" in done.stdout or seen[2] < 0
    assert table(out / "results.sqlite") == table(reference.db_path)
