"""Running sweeps: results equal single simulations, reruns skip, failures are stored."""

from __future__ import annotations

import csv
import io
import json
import re
import sqlite3

import pytest

from dse.api import simulate
from dse.tiers import FIDELITIES
from dse.cli import main
from dse.config.machine import MachineConfig
from dse.sweep import cache
from dse.sweep.metrics import flatten_metrics
from dse.sweep.progress import Progress
from dse.sweep.run import run_sweep



def _expected(row: dict, fidelity: str, close) -> dict:
    """The metrics of one stored row, recomputed with dse.api.simulate (same seed), less
    the register-transfer twin's FPGA fit, which simulate adds to ``cost`` and a sweep
    point does not store."""
    from dse.config import load_scene
    cfg = MachineConfig.model_validate_json(row["config_json"])
    scene = load_scene(close) if row["scene_index"] == 1 else None
    res = simulate(cfg, scene, fidelity=fidelity, base_dir=close.parent, seed=row["seed"])
    return {k: v for k, v in flatten_metrics(res.to_json()).items()
            if not k.startswith("cost_fpga_")}


def test_analytic_points_equal_dse_simulate_exactly(tmp_path, close_scene, rows_as_dicts,
                                                    tiny_sweep, write_sweep):
    s = run_sweep(write_sweep(tmp_path, tiny_sweep), tmp_path / "out", jobs=1, progress=False)
    assert (s.planned, s.ran, s.stored_done, s.stored_failed) == (60, 60, 60, 0)
    rows = rows_as_dicts(s.db_path)
    assert [r["point_index"] for r in rows] == sorted(r["point_index"] for r in rows)
    for row in rows:
        want = _expected(row, "analytic", close_scene)
        assert row["frame_time_s"] == want.pop("frame_time_s")
        for key, value in want.items():
            assert row[key] == value, (row["point_index"], key)
        assert row["status"] == "done" and row["error"] is None
        assert row["fidelity"] == "analytic" and row["tool_version"]
        assert json.loads(row["config_json"])["volume"]["n"] == row["volume.n"]


@pytest.mark.parametrize("fidelity", [f for f in FIDELITIES if f != "analytic"])
def test_every_tier_the_api_lists_gives_what_dse_simulate_gives(tmp_path, fidelity, close_scene,
                                                                rows_as_dicts, write_sweep):
    body = f"""
        scenes: [standard, {close_scene}]
        axes:
          memory.cycle_ns: [25, 190]
          fifo.rdp_pvm: [1, 4]
        derived:
          screen.width: 24
          screen.height: 16
          volume.n: 256
          vmu.nodes: 256
        fidelity: {fidelity}
    """
    s = run_sweep(write_sweep(tmp_path, body), tmp_path / "out", jobs=1, progress=False)
    rows = rows_as_dicts(s.db_path)
    assert [r["status"] for r in rows] == ["done"] * 8, [r["error"] for r in rows]
    for row in rows:
        want = _expected(row, fidelity, close_scene)
        assert row["frame_time_s"] == want.pop("frame_time_s")
        assert {k: row[k] for k in want} == want


def test_a_rerun_skips_every_stored_point_and_changes_nothing(tmp_path, points_table, tiny_sweep,
                                                              write_sweep):
    path = write_sweep(tmp_path, tiny_sweep)
    first = run_sweep(path, tmp_path / "out", jobs=1, progress=False)
    before = points_table(first.db_path, ignore=())
    again = run_sweep(path, tmp_path / "out", jobs=1, progress=False)
    assert (again.ran, again.already_stored) == (0, 60)
    assert points_table(again.db_path, ignore=()) == before


def test_results_do_not_depend_on_the_number_of_worker_processes(tmp_path, points_table,
                                                                 tiny_sweep, write_sweep):
    path = write_sweep(tmp_path, tiny_sweep)
    serial = run_sweep(path, tmp_path / "serial", jobs=1, progress=False)
    pool = run_sweep(path, tmp_path / "pool", jobs=2, progress=False)
    assert "2 worker processes" in pool.executor
    assert points_table(serial.db_path) == points_table(pool.db_path)


def test_geometry_is_computed_once_per_scene_screen_culling_and_n(tmp_path, tiny_sweep,
                                                                  write_sweep):
    cache.clear()
    s = run_sweep(write_sweep(tmp_path, tiny_sweep.replace(
        "rdp.culling: [true, false]", "rdp.culling: [true, false]\n  vcp.node_pipeline_stages: "
                                      "[1, 2, 4]")), tmp_path / "out", jobs=1, progress=False)
    assert s.planned == 180
    # standard: 4 n x 2 culling; close-oblique: 2 n x 2 culling.  No stream for analytic.
    assert cache.stats() == {"geometry": 6, "counts": 12, "streams": 0}


def test_timing_only_sweeps_never_read_voxels(tmp_path, write_sweep):
    import numpy as np
    import pyvista as pv
    grid = pv.ImageData(dimensions=(20, 18, 16))
    grid.point_data["v"] = np.zeros(20 * 18 * 16, dtype=np.uint8)
    grid.save(tmp_path / "vol.vti")
    # Keep the header, destroy the voxels: any attempt to load them would fail the points.
    text = (tmp_path / "vol.vti").read_text()
    (tmp_path / "vol.vti").write_text(re.sub(r"(<DataArray[^>]*>)[^<]*", r"\1 not voxels ", text))
    with pytest.warns(UserWarning, match="raised an error while reading"):
        with pytest.raises(KeyError):              # the voxels really are unreadable
            pv.read(tmp_path / "vol.vti").point_data["v"]
    (tmp_path / "scene.yaml").write_text(
        "camera: {eye: [60, -40, 30], look_at: [10, 9, 8]}\nvolume: {path: vol.vti}\n")
    path = write_sweep(tmp_path, "scenes: [scene.yaml]\naxes:\n  memory.cycle_ns: [50, 100]\n"
                                 "derived:\n  screen.width: 32\n  screen.height: 32\n")
    for fidelity in ("analytic", "event"):
        s = run_sweep(write_sweep(tmp_path, path.read_text() + f"fidelity: {fidelity}\n",
                                  f"{fidelity}.yaml", model=None), tmp_path / fidelity, jobs=1,
                      progress=False)
        assert (s.stored_done, s.stored_failed) == (2, 0), s.first_failures


def test_a_point_that_raises_is_stored_failed_and_the_sweep_goes_on(tmp_path, monkeypatch, capsys,
                                                                    points_table, rows_as_dicts,
                                                                    tiny_sweep, write_sweep):
    import dse.sweep.point as point
    real = point._timing_result

    def flaky(fidelity, cfg, scene_entry, seed):
        if cfg.memory.cycle_ns == 66.25:
            raise ZeroDivisionError("boom at 66.25 ns")
        return real(fidelity, cfg, scene_entry, seed)
    monkeypatch.setattr(point, "_timing_result", flaky)
    path = write_sweep(tmp_path, tiny_sweep)
    code = main(["sweep", str(path), "--out", str(tmp_path / "out"), "--jobs", "1", "--quiet"])
    out, err = capsys.readouterr()
    assert code == 1
    assert "12 of 60 points failed" in err
    assert "stored: 48 done, 12 failed" in out
    rows = rows_as_dicts(tmp_path / "out" / "results.sqlite")
    failed = [r for r in rows if r["status"] == "failed"]
    assert len(rows) == 60 and len(failed) == 12
    assert all(r["memory.cycle_ns"] == 66.25 and r["frame_time_s"] is None for r in failed)
    assert all(r["error"].startswith("ZeroDivisionError: boom at 66.25 ns") for r in failed)
    # A rerun keeps the stored failures (same table) and still reports them ...
    monkeypatch.setattr(point, "_timing_result", real)
    before = points_table(tmp_path / "out" / "results.sqlite")
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--jobs", "1",
                 "--quiet"]) == 1
    assert points_table(tmp_path / "out" / "results.sqlite") == before
    capsys.readouterr()
    # ... and --retry-failed evaluates them again.
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--jobs", "1",
                 "--quiet", "--retry-failed"]) == 0
    assert "12 evaluated (0 failed, 12 of them retried), 48 already stored" in \
        capsys.readouterr().out
    ref = run_sweep(path, tmp_path / "ref", jobs=1, progress=False)
    assert points_table(tmp_path / "out" / "results.sqlite") == points_table(ref.db_path)


def test_a_bad_point_stops_before_anything_runs_and_leaves_no_store(tmp_path, capsys, write_sweep):
    path = write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [100, 50, 0]\n")
    code = main(["sweep", str(path), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert re.search(r"s.yaml: point 2: memory.cycle_ns = 0.0: must be > 0", err)
    assert not (tmp_path / "out").exists()


def test_a_store_of_another_sweep_is_refused(tmp_path, capsys, points_table, write_sweep):
    run_sweep(write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [100]\n", "a.yaml"),
              tmp_path / "out", jobs=1, progress=False)
    before = points_table(tmp_path / "out" / "results.sqlite", ignore=())
    other = write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [120]\n", "b.yaml")
    assert main(["sweep", str(other), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "holds the results of a different sweep" in capsys.readouterr().err
    assert points_table(tmp_path / "out" / "results.sqlite", ignore=()) == before


def test_duplicate_points_are_stored_once_under_the_first_index(tmp_path, rows_as_dicts,
                                                                write_sweep):
    path = write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [100, 50, 100.0]\n")
    s = run_sweep(path, tmp_path / "out", jobs=1, progress=False)
    assert (s.candidates, s.duplicates, s.planned) == (3, 1, 2)
    assert [r["point_index"] for r in rows_as_dicts(s.db_path)] == [0, 1]


def test_export_csv_round_trips_every_stored_value(tmp_path, capsys, rows_as_dicts, tiny_sweep,
                                                   write_sweep):
    s = run_sweep(write_sweep(tmp_path, tiny_sweep), tmp_path / "out", jobs=1, progress=False)
    target = tmp_path / "points.csv"
    assert main(["export", str(tmp_path / "out"), "--csv", str(target)]) == 0
    assert "60 rows" in capsys.readouterr().out
    with open(target, newline="") as fh:
        got = list(csv.DictReader(fh))
    header = list(got[0])
    assert header[:9] == ["point_index", "config_hash", "status", "scene", "scene_index",
                          "fidelity", "outputs", "seed", "frame_time_s"]
    assert header[9:13] == ["volume.n", "memory.cycle_ns", "rdp.culling", "vmu.nodes"]
    assert header[-4:] == ["error", "wall_s", "tool_version", "config_json"]
    stored = rows_as_dicts(s.db_path)
    for want, row in zip(stored, got):
        for key, value in want.items():
            if isinstance(value, float):
                assert float(row[key]) == value
            elif value is None:
                assert row[key] == ""
            else:
                assert row[key] == str(value)
    assert not list(tmp_path.glob(".points.csv.*"))   # no temporary file left behind


def test_export_refuses_parquet_without_pyarrow_and_writes_nothing(tmp_path, monkeypatch, capsys,
                                                                   write_sweep):
    import importlib.util
    run_sweep(write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [100]\n"), tmp_path / "out",
              jobs=1, progress=False)
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pyarrow" else real(name, *a))
    code = main(["export", str(tmp_path / "out"), "--csv", str(tmp_path / "a.csv"),
                 "--parquet", str(tmp_path / "a.parquet")])
    assert code == 2
    assert "Parquet needs pyarrow" in capsys.readouterr().err
    assert not (tmp_path / "a.csv").exists() and not (tmp_path / "a.parquet").exists()


@pytest.mark.parametrize("argv, needle", [
    (["export", "{tmp}/nothing", "--csv", "{tmp}/x.csv"], "has no sweep results"),
    (["export", "{tmp}", "--csv", "{tmp}/x.csv"], "has no sweep results"),
    (["sweep", "{tmp}/missing.yaml"], "missing.yaml: file not found"),
    (["sweep", "{sweep}", "--jobs", "0", "--out", "{tmp}/o"], "--jobs = 0: must be >= 1"),
    (["sweep", "{sweep}", "--scheduler", "tcp://127.0.0.1:9", "--out", "{tmp}/o"],
     "--scheduler = 'tcp://127.0.0.1:9': cannot reach the dask scheduler"),
])
def test_command_line_mistakes_exit_2_with_one_line(tmp_path, capsys, monkeypatch, argv, needle,
                                                    write_sweep):
    import dse.sweep.executors as executors
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT_S", 0.5)
    sweep = write_sweep(tmp_path, "axes:\n  memory.cycle_ns: [100]\n")
    argv = [a.format(tmp=tmp_path, sweep=sweep) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()     # nothing ran, so nothing is left behind


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_shows_rate_and_eta_on_a_terminal_and_plain_lines_in_a_log():
    now = [0.0]
    bar = Progress(200, stream=_Tty(), clock=lambda: now[0])
    now[0] = 2.0
    bar.update(50, failed=3)
    text = bar.stream.getvalue()
    assert "50/200 points  25.0%" in text and "25.0/s" in text and "ETA 6.0s" in text
    assert "3 failed" in text and text.startswith("\r[######")
    plain = io.StringIO()
    log = Progress(200, stream=plain, clock=lambda: now[0])
    log.update(50)                  # started at 2 s, so 0 s in: too soon for a log line
    assert plain.getvalue() == ""
    now[0] = 8.0
    log.update(60)                  # 6 s in: 60 done at 10/s, 140 left, ETA 14 s
    now[0] = 9.0
    log.update(61)                  # 1 s after the last line: nothing
    log.close()
    lines = plain.getvalue().splitlines()
    assert lines == ["progress: 60/200 points  30.0%  10.0/s  ETA 14.0s  (elapsed 6.0s)"]
    assert "\r" not in plain.getvalue() and "\x1b" not in plain.getvalue()
    slow = Progress(400, stream=_Tty(), clock=lambda: now[0])
    now[0] += 10.0
    slow.update(3)                  # 0.3 points/s is shown as such, not as 0/s
    assert "0.3/s" in slow.stream.getvalue()
    off = Progress(200, stream=_Tty(), enabled=False)
    off.update(10)
    assert off.stream.getvalue() == ""


def test_the_store_is_sqlite_with_the_promised_columns(tmp_path, tiny_sweep, write_sweep):
    s = run_sweep(write_sweep(tmp_path, tiny_sweep), tmp_path / "out", jobs=1, progress=False)
    conn = sqlite3.connect(s.db_path)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    cols = {r[1] for r in conn.execute("PRAGMA table_info(points)")}
    for c in ("point_index", "config_hash", "status", "frame_time_s", "config_json", "seed",
              "fidelity", "error", "wall_s", "tool_version", "memory.cycle_ns",
              "rays_dispatched", "latency_s", "initiation_interval_s", "utilization_vcp",
              "units_pvm_busy_s"):
        assert c in cols, c
    with pytest.raises(sqlite3.IntegrityError):
        h = conn.execute("SELECT config_hash FROM points LIMIT 1").fetchone()[0]
        conn.execute("INSERT INTO points (point_index, config_hash, status, scene, scene_index, "
                      "fidelity, outputs, seed, tool_version, config_json) VALUES "
                      "(999, ?, 'done', 's', 0, 'analytic', 'timing', 1, 'x', '{}')", (h,))


def test_points_of_a_lost_worker_are_retried_alone_and_a_killer_point_is_stored_failed(
        tmp_path, monkeypatch, rows_as_dicts, write_sweep):
    import dse.sweep.run as run_mod
    from dse.sweep.executors import SerialExecutor, WorkerLost

    class Crashy(SerialExecutor):
        """A worker 'dies' on any chunk holding point 7 (and the pool restarts)."""
        restarts = 0
        capacity = 3

        def result(self, future):
            outcomes = future.result()
            if any(o.index == 7 for o in outcomes):
                raise WorkerLost("a worker process died (simulated)")
            return outcomes

        def restart(self):
            Crashy.restarts += 1
    monkeypatch.setattr(run_mod, "make_executor", lambda *a: Crashy())
    monkeypatch.setattr(run_mod, "MAX_CHUNK", 4)
    path = write_sweep(tmp_path, "axes:\n  memory.cycle_ns: {from: 25, to: 190, steps: 20}\n"
                                 "derived:\n  screen.width: 8\n  screen.height: 8\n")
    s = run_sweep(path, tmp_path / "out", progress=False)
    rows = rows_as_dicts(s.db_path)
    assert [r["point_index"] for r in rows] == list(range(20))
    assert [r["point_index"] for r in rows if r["status"] == "failed"] == [7]
    assert "WorkerLost: a worker process died (simulated) while evaluating this point alone" \
        in rows[7]["error"]
    assert Crashy.restarts >= 2
    # Every other point, retried alone, is exactly what an undisturbed run stores.
    ref = run_sweep(path, tmp_path / "ref", jobs=1, progress=False)
    for got, want in zip(rows, rows_as_dicts(ref.db_path)):
        if got["point_index"] != 7:
            assert {k: v for k, v in got.items() if k != "wall_s"} == \
                {k: v for k, v in want.items() if k != "wall_s"}
