"""The search's own table in the sweep store: which points each search proposed, in order.

``search_trials`` (in ``DIR/results.sqlite``, beside ``points``) has one row per
proposal: the search's identity, the workload, the trial number, the round, the
proposed parameters, the point's ``config_hash`` (NULL when it was not a valid
point) and the trial's state.  Rows of a round are committed together once the
round's points are stored; a rerun replays them into the sampler, so a search
resumed after a kill proposes what the uninterrupted one would have.
"""

from __future__ import annotations

import json

__all__ = ["ensure", "trials", "add_round", "lookup", "next_index"]

_SCHEMA = """
CREATE TABLE IF NOT EXISTS search_trials (
    identity TEXT NOT NULL,
    workload INTEGER NOT NULL,
    trial INTEGER NOT NULL,
    round INTEGER NOT NULL,
    params_json TEXT NOT NULL,
    config_hash TEXT,
    state TEXT NOT NULL,
    counted INTEGER NOT NULL,
    note TEXT,
    PRIMARY KEY (identity, workload, trial));
"""


def ensure(conn) -> None:
    """Create the ``search_trials`` table in the store's connection if it is missing."""
    conn.executescript(_SCHEMA)


def trials(conn, identity: str, workload: int) -> list[tuple]:
    """(trial, round, params, config_hash, state, counted, note) in trial order."""
    rows = conn.execute("SELECT trial, round, params_json, config_hash, state, counted, note "
                        "FROM search_trials WHERE identity = ? AND workload = ? "
                        "ORDER BY trial", (identity, workload)).fetchall()
    return [(t, r, json.loads(p), h, s, bool(c), n) for t, r, p, h, s, c, n in rows]


def add_round(conn, identity: str, workload: int, rows: list[tuple]) -> None:
    """Commit one round: rows of (trial, round, params, config_hash, state, counted, note)."""
    conn.execute("BEGIN IMMEDIATE")
    try:
        conn.executemany(
            "INSERT OR REPLACE INTO search_trials VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
            [(identity, workload, t, r, json.dumps(p, sort_keys=True), h, s, int(c), n)
             for t, r, p, h, s, c, n in rows])
    except BaseException:
        conn.execute("ROLLBACK")
        raise
    conn.execute("COMMIT")


def lookup(conn, columns: list[str], hashes: list[str]) -> dict[str, dict]:
    """Stored points by config hash, each a dict of ``columns`` (which must include
    ``config_hash``); a hash the store does not hold is absent.  Read 500 at a time."""
    out: dict[str, dict] = {}
    if not hashes:
        return out
    q = ", ".join('"' + c.replace('"', '""') + '"' for c in columns)
    for k in range(0, len(hashes), 500):
        part = hashes[k:k + 500]
        sql = f"SELECT {q} FROM points WHERE config_hash IN ({', '.join('?' * len(part))})"
        for row in conn.execute(sql, part):
            d = dict(zip(columns, row))
            out[d["config_hash"]] = d
    return out


def next_index(conn) -> int:
    """The first point index after every point the store holds (0 for an empty store)."""
    v = conn.execute("SELECT MAX(point_index) FROM points").fetchone()[0]
    return 0 if v is None else int(v) + 1

