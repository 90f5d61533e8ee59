"""Exporting a sweep's table for pandas and friends: CSV always, Parquet with pyarrow.

Column order: the identifying columns, the frame time, the swept and derived
keys (in the sweep file's order), every metric (sorted by name), then the
error, wall time, tool version and the resolved config JSON.  Rows are in
``point_index`` order.  Floats are written in their shortest round-trip form,
so reading the CSV back gives the stored values exactly; an empty field is a
missing value.  Files are written to a temporary name and renamed, so a
failed export never leaves a half-written file.
"""

from __future__ import annotations

import csv
import importlib.util
import json
from pathlib import Path

from ..errors import InputError
from ..io.atomic import atomic_path
from .store import FIXED_COLUMNS, Store

__all__ = ["export_columns", "export_csv", "export_parquet", "require_pyarrow", "HEAD", "TAIL"]

HEAD = ("point_index", "config_hash", "status", "scene", "scene_index", "fidelity", "outputs",
        "seed", "frame_time_s")
TAIL = ("error", "wall_s", "tool_version", "config_json")


def export_columns(store: Store) -> list[str]:
    """The table's columns in export order (see the module docstring)."""
    cols = store.columns()
    values = [c for c in json.loads(store.meta().get("value_columns", "[]")) if c in cols]
    rest = sorted(c for c in cols if c not in FIXED_COLUMNS and c not in values)
    return [*HEAD, *values, *rest, *TAIL]


def _check_folder(path: Path) -> None:
    """InputError naming ``path`` when the folder it would be written in does not exist."""
    folder = Path(path).parent if str(Path(path).parent) else Path(".")
    if not folder.is_dir():
        raise InputError("folder does not exist", source=str(path))


def export_csv(store: Store, path: Path) -> int:
    """Write every row to ``path`` as CSV; returns the number of rows."""
    cols = export_columns(store)
    _check_folder(path)
    n = 0
    with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for row in store.rows(cols):
            w.writerow("" if v is None else repr(v) if isinstance(v, float) else v
                       for v in row)
            n += 1
    return n


def require_pyarrow(path: Path) -> None:
    """InputError (from ``--parquet``, naming ``path``) when pyarrow, an optional
    dependency, is not installed."""
    if importlib.util.find_spec("pyarrow") is None:
        raise InputError("Parquet needs pyarrow, which is not installed", source="--parquet",
                         value=str(path), fix="pip install pyarrow, or use --csv")


def export_parquet(store: Store, path: Path) -> int:
    """Write every row to ``path`` as Parquet (needs pyarrow); returns the number of rows."""
    require_pyarrow(path)
    import pyarrow as pa
    import pyarrow.parquet as pq
    cols = export_columns(store)
    data = {c: [] for c in cols}
    for row in store.rows(cols):
        for c, v in zip(cols, row):
            data[c].append(v)
    table = pa.table({c: _column(v) for c, v in data.items()})
    _check_folder(path)
    with atomic_path(path) as tmp:
        pq.write_table(table, str(tmp))
    return table.num_rows


def _column(values: list):
    """A pyarrow array; a column mixing ints and floats becomes float, other mixes text."""
    import pyarrow as pa
    kinds = {type(v) for v in values if v is not None}
    if kinds <= {int, float} and float in kinds:
        values = [None if v is None else float(v) for v in values]
    elif len(kinds) > 1:
        values = [None if v is None else str(v) for v in values]
    return pa.array(values)
