"""Nothing lost, always the same answer: random SIGKILLs, a read-only folder, a full disk,
and byte-identical results across runs and worker counts."""

from __future__ import annotations

import os
import random
import sqlite3
import subprocess
import sys
import time

import pytest

from dse.cli import main
from dse.sweep.run import run_sweep


SWEEP = """
name: stress-kill
axes:
  memory.cycle_ns: {from: 25, to: 190, steps: 40}
  vcp.node_latency_ns: {from: 20, to: 320, steps: 10, scale: log}
  vcp.node_pipeline_stages: [1, 2, 3, 4, 5]
derived:
  screen.width: 64
  screen.height: 48
fidelity: analytic
"""
TOTAL = 2000


@pytest.mark.slow
def test_random_sigkills_then_resume_equal_an_uninterrupted_run(tmp_path, root_dir, write_sweep,
                                                               points_table):
    path = write_sweep(tmp_path, SWEEP)
    ref = tmp_path / "ref"
    run_sweep(path, ref, jobs=1)
    rng = random.Random(20261213)            # seeded delays: the same kills every run
    out = tmp_path / "killed"
    for k in range(5):
        proc = subprocess.Popen([sys.executable, "-m", "dse", "sweep", str(path), "--out",
                                 str(out), "--quiet", "--jobs", str(1 + k % 2)], cwd=root_dir,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.5, 3.0))
        proc.kill()
        proc.wait()
    assert main(["sweep", str(path), "--out", str(out), "--quiet", "--jobs", "2"]) == 0
    cols, rows = points_table(out / "results.sqlite")
    assert (cols, rows) == points_table(ref / "results.sqlite")
    idx = [r[cols.index("point_index")] for r in rows]
    assert idx == list(range(TOTAL))          # none missing, none repeated


SMALL = """
name: small
axes:
  memory.cycle_ns: {from: 25, to: 190, steps: 6}
  vcp.node_pipeline_stages: [1, 2]
derived:
  screen.width: 32
  screen.height: 32
fidelity: analytic
"""


def _mount_tmpfs(folder, size="4m") -> bool:
    """Mount a small tmpfs on ``folder`` (needs root); False where that is not permitted."""
    folder.mkdir(parents=True, exist_ok=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)],
                       capture_output=True)
    return r.returncode == 0


def _umount(folder) -> None:
    subprocess.run(["umount", str(folder)], capture_output=True)


def _fill(folder) -> None:
    """Use up the file system's remaining space."""
    with open(folder / "filler", "wb", buffering=0) as fh:
        try:
            while True:
                fh.write(b"\0" * 4096)
        except OSError:
            pass


def _stored_then_broken(tmp_path, capsys, monkeypatch, mode, write_sweep, table):
    """Store a small sweep, break the folder (``mode``), rerun a larger one: exit status,
    error text, and the rows before and after (``table``: the points_table fixture)."""
    from dse.sweep.store import Store
    bigger = write_sweep(tmp_path, SMALL.replace("steps: 6", "steps: 400"), name="big.yaml")
    mnt = tmp_path / "mnt"
    mounted = _mount_tmpfs(mnt)
    out = mnt / "out"
    try:
        # A first run interrupted (Ctrl-C) after 50 points: the rerun has points to write.
        add, count = Store.add_point, [0]

        def interrupted(self, row):
            count[0] += 1
            if count[0] > 50:
                raise KeyboardInterrupt
            return add(self, row)
        monkeypatch.setattr(Store, "add_point", interrupted)
        assert main(["sweep", str(bigger), "--out", str(out), "--quiet", "--jobs", "1"]) == 130
        monkeypatch.undo()
        stored = table(out / "results.sqlite")
        assert 0 < len([r for r in stored[1] if r[stored[0].index("status")] == "done"]) < 800
        capsys.readouterr()
        if mode == "full" and mounted:
            _fill(mnt)
        elif mode == "full":
            real = sqlite3.connect

            class FullDisk(sqlite3.Connection):
                def execute(self, sql, *a):
                    if sql.lstrip().upper().startswith(("INSERT", "UPDATE", "REPLACE")):
                        raise sqlite3.OperationalError("database or disk is full")
                    return super().execute(sql, *a)

                def executemany(self, sql, *a):
                    raise sqlite3.OperationalError("database or disk is full")
            monkeypatch.setattr(sqlite3, "connect",
                                lambda *a, **k: real(*a, factory=FullDisk, **k))
        elif mounted:
            subprocess.run(["mount", "-o", "remount,ro", str(mnt)], check=True)
        else:
            os.chmod(out, 0o555)
            os.chmod(out / "results.sqlite", 0o444)
        rc = main(["sweep", str(bigger), "--out", str(out), "--quiet", "--jobs", "1"])
        err = capsys.readouterr().err
        monkeypatch.undo()
        if mode == "full" and mounted:
            (mnt / "filler").unlink()
        after = table(out / "results.sqlite")
        return rc, err, stored, after
    finally:
        if mounted:
            _umount(mnt)
        elif out.exists():
            os.chmod(out, 0o755)


@pytest.mark.parametrize("mode", ["full", "read-only"])
def test_full_disk_and_read_only_folder_are_clean_errors_and_keep_results(
        tmp_path, capsys, monkeypatch, mode, write_sweep, points_table):
    rc, err, stored, after = _stored_then_broken(tmp_path, capsys, monkeypatch, mode,
                                                 write_sweep, points_table)
    assert rc == 2, err
    assert err.startswith("error:") and "Traceback" not in err, err
    assert "cannot write the results" in err, err      # not some other refusal
    cols, rows = stored
    a_cols, a_rows = after
    by_index = {r[a_cols.index("point_index")]: r for r in a_rows}
    for r in rows:            # every point stored before is still there, unchanged
        assert by_index.get(r[cols.index("point_index")]) == r


def test_results_are_byte_identical_across_runs_and_worker_counts(tmp_path, write_sweep,
                                                                  points_table):
    path = write_sweep(tmp_path, SMALL)
    tables = []
    for name, jobs in (("a", 1), ("b", 1), ("c", 2)):
        run_sweep(path, tmp_path / name, jobs=jobs)
        tables.append(points_table(tmp_path / name / "results.sqlite"))
    assert tables[0] == tables[1] == tables[2]
    import csv
    csvs = []
    for name in "abc":
        f = tmp_path / f"{name}.csv"
        assert main(["export", str(tmp_path / name), "--csv", str(f)]) == 0
        rows = list(csv.reader(f.read_text().splitlines()))
        keep = [i for i, c in enumerate(rows[0]) if c != "wall_s"]   # measured, not computed
        assert len(keep) == len(rows[0]) - 1
        csvs.append([[r[i] for i in keep] for r in rows])
    assert csvs[0] == csvs[1] == csvs[2]


def test_render_images_are_byte_identical_across_runs(tmp_path, models_dir):
    scene = tmp_path / "s.yaml"
    scene.write_text("camera: {eye: [40, -30, 25], look_at: [8, 8, 8]}\n"
                     "volume: {synthetic: blobs, size: 17}\n"
                     "transfer: {opacity: [[0, 0.0], [255, 0.3]]}\n")
    images = []
    for k, over in enumerate([[], [], ["--set", "vcp.datapath_bits=10"],
                              ["--set", "vcp.datapath_bits=10"]]):
        f = tmp_path / f"i{k}.exr"
        assert main(["render", str(models_dir / "akashi92.yaml"), "--scene", str(scene),
                     "-o", str(f), "--set", "screen.width=24", "--set", "screen.height=20"]
                    + over) == 0
        images.append(f.read_bytes())
    assert images[0] == images[1] and images[2] == images[3]
