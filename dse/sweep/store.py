"""The sweep's SQLite store: ``DIR/results.sqlite``, one row per point, nothing lost.

Tables:

``points``
    One row per finished point, unique on ``config_hash``.  Fixed columns:
    ``point_index``, ``config_hash``, ``status`` (``done`` | ``failed``),
    ``frame_time_s``, ``scene``, ``scene_index``, ``fidelity``, ``outputs``,
    ``seed``, ``error``, ``wall_s``, ``tool_version``, ``config_json`` (the
    resolved machine config).  Then one column per swept or derived key
    (named by the key, e.g. ``memory.cycle_ns``) and one per metric (units in
    the names, see :mod:`dse.sweep.metrics`), added as they first appear.
    Metric columns have no declared type, so every value is stored exactly as
    the tier gave it (an int stays an int, a float keeps all its bits).
``plan``
    The validated points of the current run (rewritten by every run).
``meta``
    The sweep's identity and description, as key/value text.

Durability: WAL journal, ``synchronous=NORMAL``, and one transaction per
finished point.  A committed point survives the process being killed at any
moment (SIGKILL included); an uncommitted one is simply absent, and a rerun
computes it.  (Power loss may lose the last few commits, never corrupt the
file.)
"""

from __future__ import annotations

import sqlite3
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterable, Iterator, Optional

from ..errors import InputError

__all__ = ["Store", "FIXED_COLUMNS", "DB_NAME"]

DB_NAME = "results.sqlite"
FIXED_COLUMNS = ("point_index", "config_hash", "status", "frame_time_s", "scene", "scene_index",
                 "fidelity", "outputs", "seed", "error", "wall_s", "tool_version",
                 "config_json")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS plan (
    point_index INTEGER PRIMARY KEY,
    config_hash TEXT NOT NULL UNIQUE,
    scene_index INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    config_json TEXT NOT NULL,
    values_json TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS points (
    point_index INTEGER NOT NULL,
    config_hash TEXT NOT NULL UNIQUE,
    status TEXT NOT NULL CHECK (status IN ('done', 'failed')),
    frame_time_s REAL,
    scene TEXT NOT NULL,
    scene_index INTEGER NOT NULL,
    fidelity TEXT NOT NULL,
    outputs TEXT NOT NULL,
    seed INTEGER NOT NULL,
    error TEXT,
    wall_s REAL,
    tool_version TEXT NOT NULL,
    config_json TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS points_by_index ON points (point_index);
"""


def _q(name: str) -> str:
    """A quoted SQL identifier (column names may contain dots)."""
    return '"' + name.replace('"', '""') + '"'


class Store:
    """One sweep's database; the only writer is the process that runs the sweep."""

    def __init__(self, path: Path, conn: sqlite3.Connection, created: bool) -> None:
        self.path = path
        self.conn = conn
        self.created = created
        self._columns = set(self.columns())
        self._insert_sql: dict[tuple, str] = {}

    # -- opening --------------------------------------------------------------------------
    @classmethod
    def open(cls, out_dir: Path) -> "Store":
        """Open (creating if needed) ``out_dir/results.sqlite``."""
        out_dir = Path(out_dir)
        if out_dir.exists() and not out_dir.is_dir():
            raise InputError("exists and is not a folder", source="--out", value=str(out_dir))
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"cannot create the folder: {exc.strerror}", source="--out",
                             value=str(out_dir)) from None
        path = out_dir / DB_NAME
        created = not path.exists()
        try:
            conn = sqlite3.connect(path, isolation_level=None, timeout=30.0)
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=NORMAL")
            # Each statement is atomic and idempotent, so a kill in between is harmless.
            conn.executescript(_SCHEMA)
        except sqlite3.DatabaseError as exc:
            raise InputError(f"is not a usable results database ({exc})", source=str(path),
                             fix="give another --out folder") from None
        return cls(path, conn, created)

    @classmethod
    def open_existing(cls, out_dir: Path) -> "Store":
        """Open an existing store for reading (export); InputError if there is none."""
        out_dir = Path(out_dir)
        path = out_dir if out_dir.suffix == ".sqlite" else out_dir / DB_NAME
        if not path.is_file():
            raise InputError("has no sweep results (no results.sqlite)", source=str(out_dir))
        try:
            conn = sqlite3.connect(f"file:{path}?mode=ro", uri=True, isolation_level=None)
            conn.execute("SELECT 1 FROM points LIMIT 1")
        except sqlite3.DatabaseError as exc:
            raise InputError(f"is not a sweep results database ({exc})",
                             source=str(path)) from None
        return cls(path, conn, False)

    def close(self) -> None:
        """Close the database connection."""
        self.conn.close()

    # -- meta and identity ----------------------------------------------------------------
    def meta(self) -> dict[str, str]:
        """The ``meta`` table as a dict (every value as text)."""
        return dict(self.conn.execute("SELECT key, value FROM meta"))

    def check_identity(self, identity: str) -> None:
        """Refuse a store that holds the results of another sweep."""
        old = self.meta().get("identity")
        if old is not None and old != identity:
            raise InputError(
                "holds the results of a different sweep (the sweep file, its model or its "
                "scenes have changed since)", source=str(self.path),
                fix="give another --out folder, or delete this one to start again")

    def set_meta(self, info: dict[str, Any]) -> None:
        """Record key/value facts about the sweep (identity, file, value columns...)."""
        with self._transaction():
            for k, v in info.items():
                self.conn.execute("INSERT INTO meta (key, value) VALUES (?, ?) "
                                  "ON CONFLICT (key) DO UPDATE SET value = excluded.value",
                                  (k, str(v)))

    @contextmanager
    def _transaction(self):
        """One ``BEGIN IMMEDIATE`` ... ``COMMIT``; rolled back on any exception."""
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        self.conn.execute("COMMIT")

    # -- the plan -------------------------------------------------------------------------
    def write_plan(self, rows: Iterable[tuple]) -> tuple[int, int]:
        """Replace the plan with ``(index, hash, scene, seed, config, values)`` rows.

        Returns (rows offered, rows kept): a row whose hash an earlier row has is
        a duplicate point and is dropped (the first index wins).  One transaction:
        on any error (a bad point) the previous plan is left as it was.
        """
        offered = 0
        c = self.conn
        sql = "INSERT OR IGNORE INTO plan VALUES (?, ?, ?, ?, ?, ?)"
        with self._transaction():
            c.execute("DELETE FROM plan")
            batch = []
            for row in rows:
                offered += 1
                batch.append(row)
                if len(batch) >= 1000:
                    c.executemany(sql, batch)
                    batch.clear()
            if batch:
                c.executemany(sql, batch)
            kept = c.execute("SELECT COUNT(*) FROM plan").fetchone()[0]
        return offered, kept

    def forget_failed(self) -> int:
        """Delete the failed rows (so a rerun evaluates those points again); how many."""
        with self._transaction():
            return self.conn.execute("DELETE FROM points WHERE status = 'failed'").rowcount

    def pending_count(self) -> int:
        """Planned points not stored yet."""
        return self.conn.execute(
            "SELECT COUNT(*) FROM plan p WHERE NOT EXISTS "
            "(SELECT 1 FROM points r WHERE r.config_hash = p.config_hash)").fetchone()[0]

    def pending(self, page: int = 1024) -> Iterator[tuple]:
        """Planned points not stored yet, in index order, read a page at a time."""
        last = -1
        while True:
            rows = self.conn.execute(
                "SELECT p.point_index, p.config_hash, p.scene_index, p.seed, p.config_json, "
                "p.values_json FROM plan p WHERE p.point_index > ? AND NOT EXISTS "
                "(SELECT 1 FROM points r WHERE r.config_hash = p.config_hash) "
                "ORDER BY p.point_index LIMIT ?", (last, page)).fetchall()
            if not rows:
                return
            yield from rows
            last = rows[-1][0]

    # -- points ---------------------------------------------------------------------------
    def columns(self) -> list[str]:
        """The points table's columns, in table order."""
        return [r[1] for r in self.conn.execute("PRAGMA table_info(points)")]

    def _ensure_columns(self, names: Iterable[str]) -> None:
        """Add every column of ``names`` the points table lacks (untyped)."""
        missing = [n for n in names if n not in self._columns]
        for name in missing:
            # Untyped: values keep their exact type (see the module docstring).
            self.conn.execute(f"ALTER TABLE points ADD COLUMN {_q(name)}")
            self._columns.add(name)

    def add_point(self, row: dict[str, Any]) -> bool:
        """Store one finished point in its own transaction; False if its hash was stored."""
        keys = tuple(row)
        sql = self._insert_sql.get(keys)
        if sql is None:
            self._ensure_columns(keys)
            sql = (f"INSERT INTO points ({', '.join(_q(k) for k in keys)}) VALUES "
                   f"({', '.join('?' * len(keys))}) ON CONFLICT (config_hash) DO NOTHING")
            self._insert_sql[keys] = sql
        with self._transaction():
            cur = self.conn.execute(sql, tuple(row.values()))
        return cur.rowcount == 1

    def status_counts(self) -> dict[str, int]:
        """{'done': n, 'failed': m} over the whole table."""
        out = {"done": 0, "failed": 0}
        for status, n in self.conn.execute("SELECT status, COUNT(*) FROM points GROUP BY status"):
            out[status] = n
        return out

    def failed_points(self, limit: int = 5) -> list[tuple[int, str]]:
        """(index, error) of the first failed points."""
        return list(self.conn.execute("SELECT point_index, error FROM points WHERE "
                                      "status = 'failed' ORDER BY point_index LIMIT ?",
                                      (limit,)))

    def rows(self, columns: Optional[list[str]] = None) -> Iterator[tuple]:
        """Every stored point in index order (the given columns, or all)."""
        cols = columns or self.columns()
        sql = f"SELECT {', '.join(_q(c) for c in cols)} FROM points ORDER BY point_index"
        yield from self.conn.execute(sql)
