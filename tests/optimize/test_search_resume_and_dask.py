"""A search killed mid-run and rerun ends as an uninterrupted one; Dask gives the same front."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest
from distributed import LocalCluster

from dse.errors import InputError
from dse.optimize import run_search
from dse.sweep.store import Store


def _stored(out) -> int:
    """Points stored in the store in ``out`` (-1 while it cannot be read)."""
    try:
        store = Store.open_existing(out)
    except (InputError, sqlite3.Error):      # not created yet, or its tables not yet
        return -1
    try:
        return sum(store.status_counts().values())
    except sqlite3.Error:
        return -1
    finally:
        store.close()


@pytest.mark.parametrize("algorithm,runs", [("auto", "pareto-local"), ("tpe", "tpe")])
def test_a_killed_search_resumes_to_the_uninterrupted_result(tmp_path, root_dir, small_search,
                                                             write_search, replace_once,
                                                             algorithm, runs):
    bigger = replace_once(replace_once(replace_once(small_search, "budget: 12", "budget: 32"),
                                       "{choices: [25, 50, 100]}",
                                       "{choices: [20, 25, 30, 40, 50, 70, 100, 150]}"),
                          "{low: 1, high: 2, integer: true}", "{low: 1, high: 4, integer: true}")
    # A parameter constraint too: the grid search never proposes what it drops.
    bigger = replace_once(bigger, '["frame_time_s <= 0.05"]',
                          '["frame_time_s <= 0.05", "vmu.nodes * memory.cycle_ns >= 100"]')
    path = write_search(tmp_path, bigger + f"algorithm: {algorithm}\n")
    ref = run_search(path, tmp_path / "ref", jobs=1, progress=False)
    assert len(ref.workloads[0].evaluations) == 32 and ref.workloads[0].algorithm == runs
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "dse", "optimize", str(path), "--out",
                             str(out), "--quiet", "--jobs", "1"], cwd=root_dir,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    db = out / "results.sqlite"
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if db.exists() and _stored(out) >= 10:
                break
            time.sleep(0.002)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the search ended before it could be killed"
    at_kill = _stored(out)
    assert 10 <= at_kill < 32 and not (out / "front.json").exists()
    resumed = run_search(path, out, jobs=1, progress=False)
    assert resumed.evaluated_now == 32 - at_kill      # nothing evaluated twice
    for name in ("front.json", "history.json"):
        assert (out / name).read_bytes() == (tmp_path / "ref" / name).read_bytes()


def test_local_workers_and_dask_give_the_same_front(tmp_path, small_search, write_search):
    path = write_search(tmp_path, small_search)
    local = run_search(path, tmp_path / "local", jobs=2, progress=False)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                      host="127.0.0.1", dashboard_address=None) as cluster:
        remote = run_search(path, tmp_path / "dask", scheduler=cluster.scheduler_address,
                            progress=False)
    assert local.executor.startswith("local") and remote.executor.startswith("dask")
    for name in ("front.json", "history.json"):
        assert (tmp_path / "dask" / name).read_bytes() == \
            (tmp_path / "local" / name).read_bytes()
