"""Fixtures of the sweep tests: reading a store's points table, and a sweep long enough to be
interrupted (``write_sweep``, ``small_sweep`` and ``tiny_sweep`` come from
``tests/conftest.py``)."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from dse.stress.load import grid_sweep


def _table(db: Path, ignore=("wall_s",)) -> tuple[list[str], list[tuple]]:
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        cols = sorted(r[1] for r in conn.execute("PRAGMA table_info(points)")
                      if r[1] not in ignore)
        sql = f"SELECT {', '.join(chr(34) + c + chr(34) for c in cols)} FROM points " \
              "ORDER BY point_index"
        return cols, conn.execute(sql).fetchall()
    finally:
        conn.close()


def _stored(db: Path) -> int:
    try:
        conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=0.2)
        try:
            return conn.execute("SELECT COUNT(*) FROM points").fetchone()[0]
        finally:
            conn.close()
    except sqlite3.Error:       # not created yet, or its tables not yet
        return -1


@pytest.fixture(scope="session")
def points_table():
    """``points_table(db, ignore=("wall_s",))``: (sorted column names, rows in index order)
    of a store's points table, the measured wall time left out."""
    return _table


@pytest.fixture(scope="session")
def stored_points():
    """``stored_points(db)``: how many rows the points table holds (-1 while it cannot be
    read: not created yet, or locked)."""
    return _stored


@pytest.fixture(scope="session")
def rows_as_dicts():
    """``rows_as_dicts(db)``: every stored point as a dict of all its columns."""
    def rows(db: Path) -> list[dict]:
        cols, values = _table(db, ignore=())
        return [dict(zip(cols, r)) for r in values]
    return rows


#: Points of :func:`long_sweep`.
LONG_SWEEP_POINTS = 6000


@pytest.fixture(scope="session")
def long_sweep() -> tuple[str, int]:
    """(the text of a 6,000-point analytic sweep, 6000): long enough (about a second) to be
    killed or interrupted mid-run."""
    return grid_sweep("kill-me", 60, 10), LONG_SWEEP_POINTS
