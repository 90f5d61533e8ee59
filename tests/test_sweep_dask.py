"""Sweeps on a dask.distributed cluster (a real LocalCluster on loopback) match local runs."""

from __future__ import annotations

import pytest
from distributed import LocalCluster

from dse.cli import main
from dse.sweep.run import run_sweep

from test_sweep_common import SMALL, table, write_sweep

TINY = SMALL.replace("  vmu.nodes: volume.n\n",
                     "  vmu.nodes: volume.n\n  screen.width: 40\n  screen.height: 30\n")


def _cluster(processes: bool, workers: int) -> LocalCluster:
    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes,
                        protocol="tcp", host="127.0.0.1", dashboard_address=None)


def test_a_dask_cluster_gives_the_same_table_as_this_process(tmp_path):
    path = write_sweep(tmp_path, TINY)
    local = run_sweep(path, tmp_path / "local", jobs=1, progress=False)
    with _cluster(processes=False, workers=2) as cluster:
        remote = run_sweep(path, tmp_path / "dask", scheduler=cluster.scheduler_address,
                           progress=False)
    assert remote.executor.startswith("dask (tcp://127.0.0.1:")
    assert remote.stored_done == local.stored_done == 60
    assert table(remote.db_path) == table(local.db_path)


def test_the_files_executor_key_selects_dask_and_a_local_run_resumes_it(tmp_path, capsys):
    with _cluster(processes=False, workers=1) as cluster:
        path = write_sweep(tmp_path, TINY + f"executor: {cluster.scheduler_address}\n")
        assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
        assert "on dask (tcp://127.0.0.1:" in capsys.readouterr().out
    # The cluster is gone; a local rerun of the same store finds everything stored.
    again = run_sweep(path, tmp_path / "out", jobs=1, progress=False)
    assert (again.ran, again.already_stored) == (0, 60)
    ref = run_sweep(write_sweep(tmp_path, TINY, "plain.yaml"), tmp_path / "ref", jobs=1,
                    progress=False)
    assert table(again.db_path) == table(ref.db_path)


@pytest.mark.slow
def test_dask_worker_processes_give_the_same_table(tmp_path):
    path = write_sweep(tmp_path, TINY)
    local = run_sweep(path, tmp_path / "local", jobs=1, progress=False)
    with _cluster(processes=True, workers=1) as cluster:
        remote = run_sweep(path, tmp_path / "dask", scheduler=cluster.scheduler_address,
                           progress=False)
    assert table(remote.db_path) == table(local.db_path)
