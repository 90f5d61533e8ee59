"""Helpers shared by the sweep tests (this module has no tests of its own)."""

from __future__ import annotations

import sqlite3
import textwrap
from pathlib import Path

from conftest import MODELS, SCENES

MODEL = MODELS / "akashi92.yaml"
CLOSE = SCENES / "close-oblique.yaml"
AXIS_FRONT = SCENES / "axis-front.yaml"


def write_sweep(folder: Path, body: str, name: str = "s.yaml", model: Path | None = MODEL) -> Path:
    """Write a sweep file; ``model:`` is filled in unless the body sets it."""
    text = textwrap.dedent(body)
    if model is not None and "model:" not in text:
        text = f"model: {model}\n" + text
    path = folder / name
    path.write_text(text)
    return path


def table(db: Path, ignore=("wall_s",)) -> tuple[list[str], list[tuple]]:
    """(sorted column names, rows in index order) of a points table, wall time left out."""
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        cols = sorted(r[1] for r in conn.execute("PRAGMA table_info(points)")
                      if r[1] not in ignore)
        sql = f"SELECT {', '.join(chr(34) + c + chr(34) for c in cols)} FROM points " \
              "ORDER BY point_index"
        return cols, conn.execute(sql).fetchall()
    finally:
        conn.close()


def rows_as_dicts(db: Path) -> list[dict]:
    cols, rows = table(db, ignore=())
    return [dict(zip(cols, r)) for r in rows]


#: A small analytic sweep over the paper's axes on two scenes (60 points).
SMALL = f"""
name: small
scenes: [standard, {CLOSE}]
axes:
  volume.n: {{from: 64, to: 512, steps: 4, scale: log}}
  memory.cycle_ns: {{from: 25, to: 190, steps: 5}}
  rdp.culling: [true, false]
derived:
  vmu.nodes: volume.n
constraints:
  - max(scene.nx, scene.ny, scene.nz) <= volume.n
fidelity: analytic
"""
