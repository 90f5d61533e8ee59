"""Nothing lost: a sweep killed with SIGKILL at any moment, then rerun, gives the full table."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from dse.sweep.run import run_sweep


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


def _run_and_kill(path, out, at_rows: int, jobs: str, root, stored) -> int:
    """Start ``dse sweep`` (from ``root``, so it imports this tree's code), SIGKILL it once
    ``at_rows`` rows are stored; rows at the kill (``stored``: the fixture).

    Its worker processes must not outlive it.
    """
    db = out / "results.sqlite"
    proc = subprocess.Popen([sys.executable, "-m", "dse", "sweep", str(path), "--out", str(out),
                             "--quiet", "--jobs", jobs], cwd=root, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if db.exists() and (at_rows < 0 or stored(db) >= at_rows):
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
    return stored(db)


@pytest.mark.slow
def test_killed_and_rerun_sweep_equals_an_uninterrupted_run(tmp_path, root_dir, write_sweep,
                                                            long_sweep, points_table,
                                                            stored_points):
    text, total = long_sweep
    path = write_sweep(tmp_path, text)
    reference = run_sweep(path, tmp_path / "reference", jobs=1, progress=False)
    assert reference.stored_done == total
    out = tmp_path / "killed"
    seen = []
    # While the plan is written, early in the run, and late in the run; in worker
    # processes and in-process.
    for at_rows, jobs in ((-1, "2"), (200, "2"), (3000, "1")):
        seen.append(_run_and_kill(path, out, at_rows, jobs, root_dir, stored_points))
    assert seen[1] < total and seen[2] < total
    assert seen == sorted(seen)            # committed points are never lost
    done = subprocess.run([sys.executable, "-m", "dse", "sweep", str(path), "--out", str(out),
                           "--quiet", "--resume"], cwd=root_dir, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert f"{seen[2]} already stored" in done.stdout or seen[2] < 0
    assert points_table(out / "results.sqlite") == points_table(reference.db_path)
