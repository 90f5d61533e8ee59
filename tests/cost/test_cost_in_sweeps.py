"""What a design costs in sweep and search rows, and parts as a design parameter.

The machine and parts are tests/cost/conftest.py's (n = 16, 256 rays, a 1024 x 8 SRAM):
48 chips, 4096 reads, 2.173064e-4 J a frame at 100 ns, $480 (tests/cost/test_cost_by_hand.py
works them)."""

from __future__ import annotations

import sqlite3
import textwrap

import pytest

from dse.optimize.engine import run_search
from dse.sweep import run_sweep

FRAME_S = 255 * 100e-9 + 555e-9
ENERGY_J = 4096 * 0.5 * 100e-9 + 48 * 0.01 * FRAME_S


def _rows(db):
    conn = sqlite3.connect(db)
    conn.row_factory = sqlite3.Row
    rows = [dict(r) for r in conn.execute("SELECT * FROM points ORDER BY point_index")]
    conn.close()
    return rows


def _write(path, model, body: str):
    """A sweep or search file at ``path`` on machine file ``model``: ``body`` below the
    schema version and the model."""
    path.write_text(f"schema_version: 1\nmodel: {model}\n" + textwrap.dedent(body))
    return path


def test_a_sweep_over_parts_stores_their_cost_and_a_part_too_slow_as_infeasible(
        tmp_path, small_machine, parts):
    # memory.part as a design parameter: three parts (paths relative to the sweep file) at
    # two memory cycles; the 100 ns part cannot run a 50 ns memory, the DRAM part is of
    # the wrong kind for an sram memory.
    sweep = _write(tmp_path / "s.yaml", small_machine(), """\
        axes:
          memory.part: [parts/sram100.yaml, parts/sram50.yaml, parts/dram100.yaml]
          memory.cycle_ns: [100, 50]
        fidelity: analytic
        """)
    s = run_sweep(sweep, tmp_path / "out", jobs=1, progress=False)
    rows = _rows(s.db_path)
    by = {(r["memory.part"].rsplit("/", 1)[-1], r["memory.cycle_ns"]): r for r in rows}
    assert len(by) == 6
    ok = by[("sram100.yaml", 100.0)]
    assert ok["status"] == "done"
    assert ok["cost_memory_chips"] == 48 and ok["memory_reads"] == 4096
    assert ok["energy_j"] == pytest.approx(ENERGY_J, rel=1e-12)
    assert ok["power_w"] == pytest.approx(ENERGY_J / FRAME_S, rel=1e-12)
    assert ok["cost_price_usd"] == 480.0 and ok["cost_price_year"] == 2000
    assert ok["cost_logic_devices"] is None
    fast = by[("sram50.yaml", 50.0)]
    # At 50 ns the VCP node (80 ns a ray) limits: 255 x 80 + (50 + 50 + 35 + 320 + 50) =
    # 20,905 ns; reads x 0.5 W x the part's own 50 ns cycle, plus standby over that frame.
    frame50 = 255 * 80e-9 + 505e-9
    assert fast["status"] == "done" and fast["frame_time_s"] == pytest.approx(frame50)
    assert fast["energy_j"] == pytest.approx(4096 * 0.5 * 50e-9 + 48 * 0.01 * frame50)
    slow = by[("sram100.yaml", 50.0)]
    assert slow["status"] == "failed" and slow["error"].startswith("infeasible: ")
    assert "memory.cycle_ns = 50" in slow["error"] and "sram100" in slow["error"]
    for c in (100.0, 50.0):
        wrong = by[("dram100.yaml", c)]
        assert wrong["status"] == "failed" and wrong["error"].startswith("infeasible: ")
        assert "memory.kind = sram" in wrong["error"] and "dram100" in wrong["error"]


def test_a_search_minimises_price_under_a_power_limit_choosing_parts(tmp_path, small_machine,
                                                                     parts):
    # Power: the 100 ns part at 100 ns = 8.34 W (2.173064e-4 J / 26.055 us): over the limit;
    # the 50 ns part at 100 ns = (1.024e-4 + 48 x 0.01 x 26.055e-6) J / 26.055 us = 4.41 W
    # and at 50 ns (VCP-limited, 20.905 us) = (1.024e-4 + 0.48 x 20.905e-6) / 20.905e-6 =
    # 5.378 W; all cost $480 (same chips, same price), so the faster feasible one is best.
    search = _write(tmp_path / "q.yaml", small_machine(), """\
        parameters:
          memory.part: {choices: [parts/sram100.yaml, parts/sram50.yaml]}
          memory.cycle_ns: {choices: [50, 100]}
        constraints: ["power_w <= 6"]
        objectives: {cost.price_usd: min, frame_time_s: min}
        budget: 4
        batch: 4
        seed: 1
        fidelity: analytic
        """)
    s = run_search(search, tmp_path / "o", jobs=1, progress=False)
    rows = _rows(s.db_path)
    assert len(rows) == 4
    done = [r for r in rows if r["status"] == "done"]
    assert len(done) == 3                      # sram100 at 50 ns is infeasible
    assert all(r["cost_price_usd"] == 480.0 for r in done)
    power = {(r["memory.part"].rsplit("/", 1)[-1], r["memory.cycle_ns"]): r["power_w"]
             for r in done}
    assert power[("sram100.yaml", 100)] == pytest.approx(ENERGY_J / FRAME_S)
    assert power[("sram50.yaml", 50)] == pytest.approx(
        (4096 * 0.5 * 50e-9 + 48 * 0.01 * 20.905e-6) / 20.905e-6)
    assert power[("sram50.yaml", 100)] == pytest.approx(
        (4096 * 0.5 * 50e-9 + 48 * 0.01 * FRAME_S) / FRAME_S)
    w = s.workloads[0]
    over = [e for e in w.evaluations if e.objectives is not None and e.violation > 0]
    assert len(over) == 1 and over[0].parameters["memory.part"].endswith("sram100.yaml")
    front = [e for e in w.evaluations if e.objectives is not None and e.violation == 0]
    best = min(front, key=lambda e: tuple(e.objectives.values()))
    assert list(best.objectives.values()) == [480.0, pytest.approx(20.905e-6)]


def test_a_sweep_naming_a_missing_or_bad_part_file_stops_before_it_runs(
        tmp_path, small_machine, parts, run_dse):
    parts["sram50"].write_text(parts["sram50"].read_text().replace("width_bits: 8\n", ""))
    for ref, words in (("parts/nowhere.yaml", ["part file not found", "memory.part"]),
                       ("parts/sram50.yaml", ["sram50.yaml", "width_bits", "is required"])):
        sweep = _write(tmp_path / "s.yaml", small_machine(), f"""\
            axes:
              memory.part: [{ref}]
            """)
        code, _, err = run_dse("sweep", sweep, "--out", tmp_path / "o")
        assert code == 2 and "Traceback" not in err
        assert "point 0" in err and all(w in err for w in words), err
        assert not (tmp_path / "o" / "results.sqlite").exists()


def test_a_search_knows_a_designs_chips_and_price_before_evaluating_it(tmp_path,
                                                                       small_machine, parts):
    # The part costs are the design's alone (docs/cost.md): on the 100 ns part 48 chips at
    # $10 = $480; the grid search reads them off a design before evaluating it.  A part that cannot
    # meet the design (the 100 ns part on a 50 ns memory) tells nothing before then.
    from dse.optimize.known import known_values
    from dse.optimize.spec import load_search
    from dse.sweep.spec import resolve_point
    search = _write(tmp_path / "q.yaml", small_machine(), """\
        parameters:
          memory.part: {choices: [parts/sram100.yaml]}
          memory.cycle_ns: {choices: [50, 100]}
        objectives: {cost.price_usd: min, cost.memory_chips: min, frame_time_s: min}
        budget: 2
        fidelity: analytic
        """)
    spec = load_search(search)

    def known(cycle_ns, **more):
        values = {"memory.part": str(parts["sram100"]), "memory.cycle_ns": cycle_ns, **more}
        p = resolve_point(spec.sweep, 0, values, spec.workloads[0])
        return known_values(spec.objectives, spec.leaves, p)

    assert known(100) == [480.0, 48.0, None]
    assert known(50) == [None, None, None]
