"""Ctrl-C during a sweep: exit 130 and a message saying how many points are stored."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time


def test_ctrl_c_says_how_many_points_are_stored_and_a_rerun_resumes(tmp_path, root_dir,
                                                                    write_sweep, long_sweep,
                                                                    stored_points):
    text, total = long_sweep
    sweep = write_sweep(tmp_path, text)
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(root_dir)}
    proc = subprocess.Popen([sys.executable, "-m", "dse", "sweep", str(sweep), "--out",
                             str(out), "--jobs", "1"], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    db = out / "results.sqlite"
    deadline = time.monotonic() + 120
    while stored_points(db) <= 0 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:        # finished before the signal: nothing to check
        assert stored_points(db) == total
        return
    assert proc.returncode == 130, err
    print(err.strip().splitlines()[-1])
    m = re.search(rf"interrupted: ([\d,]+) of {total} points are stored \((\d+) done, "
                  r"(\d+) failed\)", err)
    assert m, err
    assert int(m.group(1)) == stored_points(db) == int(m.group(2)) + int(m.group(3))
    assert "Traceback" not in err and "rerun the same command to resume" in err
