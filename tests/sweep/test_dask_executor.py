"""Sweeps on a dask.distributed cluster (a real LocalCluster on loopback) match local runs."""

from __future__ import annotations

import pytest
from distributed import LocalCluster

from dse.cli import main
from dse.sweep.run import run_sweep


def _cluster(processes: bool, workers: int) -> LocalCluster:
    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes,
                        protocol="tcp", host="127.0.0.1", dashboard_address=None)


def _local_and_dask(path, folder, processes: bool, workers: int):
    """(the sweep run in this process, the same sweep run on a fresh cluster)."""
    local = run_sweep(path, folder / "local", jobs=1, progress=False)
    with _cluster(processes, workers) as cluster:
        remote = run_sweep(path, folder / "dask", scheduler=cluster.scheduler_address,
                           progress=False)
    return local, remote


def test_a_dask_cluster_gives_the_same_table_as_this_process(tmp_path, write_sweep, tiny_sweep,
                                                             points_table):
    local, remote = _local_and_dask(write_sweep(tmp_path, tiny_sweep), tmp_path, False, 2)
    assert remote.executor.startswith("dask (tcp://127.0.0.1:")
    assert remote.stored_done == local.stored_done == 60
    assert points_table(remote.db_path) == points_table(local.db_path)


def test_the_files_executor_key_selects_dask_and_a_local_run_resumes_it(tmp_path, capsys,
                                                                        write_sweep, tiny_sweep,
                                                                        points_table):
    with _cluster(processes=False, workers=1) as cluster:
        path = write_sweep(tmp_path, tiny_sweep + f"executor: {cluster.scheduler_address}\n")
        assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
        assert "on dask (tcp://127.0.0.1:" in capsys.readouterr().out
    # The cluster is gone; a local rerun of the same store finds everything stored.
    again = run_sweep(path, tmp_path / "out", jobs=1, progress=False)
    assert (again.ran, again.already_stored) == (0, 60)
    ref = run_sweep(write_sweep(tmp_path, tiny_sweep, "plain.yaml"), tmp_path / "ref", jobs=1,
                    progress=False)
    assert points_table(again.db_path) == points_table(ref.db_path)


@pytest.mark.slow
def test_dask_worker_processes_give_the_same_table(tmp_path, write_sweep, tiny_sweep,
                                                   points_table):
    local, remote = _local_and_dask(write_sweep(tmp_path, tiny_sweep), tmp_path, True, 1)
    assert points_table(remote.db_path) == points_table(local.db_path)
