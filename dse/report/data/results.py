"""A sweep's stored results, read once into plain rows, with its axes recognised.

The store (``dse.sweep.store``) keeps one row per point, a value column per
axis *and* per derived key, and the sweep's ``meta``.  A report needs to know
which value columns were swept independently: the store lists them all
together (``meta['value_columns']``, axes first), so :func:`find_axes` tells
them apart from the data (a ``meta['axes']`` list, when a store has one, is
used as it is):

* a column with one value is a constant of the sweep;
* a column that is a function of an axis listed before it is derived from it
  (a derived ``vmu.nodes: volume.n``).  When that axis takes a different
  value at every point (a single-axis sweep, a Latin hypercube), any column
  is trivially a function of it, so there it counts only when it is also
  monotonic in it (``rdp.ray_setup_ns: memory.cycle_ns / 2``), which
  independent random columns are not;
* the scene is an axis when the sweep has more than one.

Nothing here draws or writes; :func:`load_results` is the only function that
reads a file (through the store's own API).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

__all__ = ["Axis", "SweepResults", "load_results", "results_from_rows", "find_axes",
           "is_number", "CONTINUOUS_LEVELS"]

#: Above this many distinct values a numeric axis is treated as continuous (binned in maps).
CONTINUOUS_LEVELS = 12
#: Metric columns that belong to the timing result (everything else measured is an image metric).
TIMING_PREFIXES = ("units_", "utilization_", "fifo_", "frames_per_s", "rays_", "latency_s",
                   "initiation_interval_s", "load_s", "ray_latency_", "events", "error_bound_s",
                   "ci_", "frames", "run_s", "frame_ends_s", "why", "tier", "bottleneck",
                   "refresh_stall_s", "filter_busy_s", "requested_fidelity", "memory_bytes",
                   "cost", "hardware", "metric_", "volume_dims", "scene", "frame_")


def is_number(v: Any) -> bool:
    """True for an int or a float that is not a bool (a stored number, not a flag)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


@dataclass(frozen=True)
class Axis:
    """One independently swept quantity (a config key, or ``scene``).

    ``kind`` is "numeric" or "categorical"; ``values`` are the distinct values,
    sorted (a scene axis keeps the sweep's scene order); ``labels`` name them as
    the sweep file wrote them (``true``/``false`` for booleans); ``derived`` are
    the keys that follow this axis."""
    key: str
    kind: str                      # 'numeric' | 'categorical'
    values: tuple                  # distinct values, sorted (categorical: first-seen order)
    labels: tuple[str, ...]        # one per value
    derived: tuple[str, ...] = ()  # keys that follow this axis

    @property
    def continuous(self) -> bool:
        """True for a numeric axis of more than :data:`CONTINUOUS_LEVELS` values (binned in
        maps)."""
        return self.kind == "numeric" and len(self.values) > CONTINUOUS_LEVELS

    def position(self, value: Any) -> float:
        """Where a point sits along the axis: its value, or its category's index."""
        if self.kind == "numeric":
            return float(value)
        return float(self.values.index(value))

    def label_of(self, value: Any) -> str:
        """The label of ``value``, one of the axis's values (ValueError otherwise)."""
        return self.labels[self.values.index(value)]


@dataclass
class SweepResults:
    """Everything a report reads from one sweep folder: ``source`` (where it was read),
    the store's ``meta``, every stored ``row`` (a dict per point, column -> value),
    the store's ``value_columns``, and what :func:`find_axes` made of them:
    ``axes``, ``constants`` (key -> the one value) and ``derived`` (key -> the axis
    it follows, "" for one derived from several)."""
    source: str
    meta: dict
    rows: list[dict]
    value_columns: list[str]
    axes: list[Axis] = field(default_factory=list)
    constants: dict = field(default_factory=dict)
    derived: dict = field(default_factory=dict)     # key -> the axis it follows

    @property
    def done(self) -> list[dict]:
        """The rows of finished points (status done, with a frame time), in store order."""
        return [r for r in self.rows if r["status"] == "done" and r["frame_time_s"] is not None]

    @property
    def failed(self) -> list[dict]:
        """The rows of every other point (failed, or done without a frame time)."""
        return [r for r in self.rows if r["status"] != "done" or r["frame_time_s"] is None]

    @property
    def name(self) -> str:
        """The sweep's name from its meta, else the folder's name."""
        return self.meta.get("name") or Path(self.source).name

    def column(self, name: str) -> bool:
        """True when some done point has a value in column ``name``."""
        return any(r.get(name) is not None for r in self.done)

    @property
    def has_interval(self) -> bool:
        """True when done points carry a sampled interval (``ci_low_s`` and ``ci_high_s``)."""
        return self.column("ci_low_s") and self.column("ci_high_s")

    @property
    def tiers(self) -> list[str]:
        """The tiers that ran the done points (the ``tier`` column, else the asked ``fidelity``),
        sorted."""
        return sorted({str(r.get("tier") or r.get("fidelity")) for r in self.done})

    @property
    def scenes(self) -> list[str]:
        """The scenes' names in the sweep's scene order."""
        seen: dict[int, str] = {}
        for r in self.rows:
            seen.setdefault(r["scene_index"], r["scene"])
        return [seen[k] for k in sorted(seen)]

    def image_metrics(self) -> list[str]:
        """The numeric columns the renderer added (PSNR, RMS, ...), in table order: every
        column that is not fixed, not a value column and not a timing metric
        (:data:`TIMING_PREFIXES`) and holds only numbers.  Empty for a timing-only
        sweep (no ``image`` or ``image_error`` output)."""
        from ...sweep.store import FIXED_COLUMNS
        outputs = {o.strip() for r in self.rows for o in str(r.get("outputs") or "").split(",")}
        if not outputs & {"image", "image_error"}:
            return []          # a timing-only sweep: every measured column is timing
        skip = set(FIXED_COLUMNS) | set(self.value_columns)
        out = []
        for c in self.rows[0].keys() if self.rows else ():
            if c in skip or c.startswith(TIMING_PREFIXES):
                continue
            vals = [r.get(c) for r in self.done if r.get(c) is not None]
            if vals and all(is_number(v) for v in vals):
                out.append(c)
        return out

    def provenance(self) -> dict:
        """Tool versions, git revision, sweep identity, a SHA-256 digest of the sorted
        config hashes with their distinct count, the range of seeds and the points'
        wall time (total, median, longest; s), as recorded in the rows and meta."""
        hashes = sorted(r["config_hash"] for r in self.rows)
        digest = hashlib.sha256("\n".join(hashes).encode()).hexdigest()
        walls = sorted(float(r["wall_s"]) for r in self.rows if r.get("wall_s") is not None)
        seeds = [r["seed"] for r in self.rows]
        versions = sorted({str(r["tool_version"]) for r in self.rows})
        return {
            "tool_versions": versions or [self.meta.get("tool_version", "?")],
            "git_revision": self.meta.get("git_revision") or self.meta.get("git_rev"),
            "identity": self.meta.get("identity"),
            "config_hash_digest": digest,
            "distinct_configs": len(set(hashes)),
            "seeds": (min(seeds), max(seeds)) if seeds else None,
            "wall_total_s": math.fsum(walls),
            "wall_median_s": walls[len(walls) // 2] if walls else None,
            "wall_max_s": walls[-1] if walls else None,
        }


def _kind(key: str) -> str:
    """The config leaf kind of ``key`` ("int", "float", "bool", "str", ...), "other" for a key that
    is not a machine config key."""
    from ...config.keys import leaf_kind, machine_leaf
    ann = machine_leaf(key)
    return leaf_kind(ann) if ann is not None else "other"


def _sort_key(v: Any):
    """A sort key putting numbers (by value) before anything else (by text)."""
    return (0, float(v), "") if isinstance(v, (int, float)) else (1, 0.0, str(v))


def _make_axis(key: str, values: list, derived: tuple[str, ...] = ()) -> Axis:
    """An :class:`Axis` of ``key`` over ``values`` (a value per row, repeats allowed):
    numeric when the config says so (or, for other keys, every value is a number),
    boolean levels false then true, other categories sorted (the scene's kept in
    order)."""
    distinct: list = []
    for v in values:
        if v not in distinct:
            distinct.append(v)
    kind = _kind(key) if key != "scene" else "str"
    numeric = kind in ("int", "float") or (
        kind == "other" and all(is_number(v) for v in distinct))
    if numeric:
        distinct.sort(key=float)
        labels = tuple(_label(v) for v in distinct)
        return Axis(key, "numeric", tuple(distinct), labels, derived)
    if kind == "bool":
        distinct.sort(key=lambda v: bool(v))
        labels = tuple("true" if v else "false" for v in distinct)
    else:
        if key != "scene":
            distinct.sort(key=_sort_key)
        labels = tuple(_label(v) for v in distinct)
    return Axis(key, "categorical", tuple(distinct), labels, derived)


def _label(v: Any) -> str:
    """A value as a tick label or table cell (:func:`dse.report.text.fmt_num`)."""
    from ..text import fmt_num
    return fmt_num(v)


def _function_of(rows: list[dict], a: str, c: str) -> bool:
    """True when column c takes one value for each value of column a."""
    seen: dict = {}
    for r in rows:
        va, vc = r.get(a), r.get(c)
        if va in seen and seen[va] != vc:
            return False
        seen.setdefault(va, vc)
    return True


def _monotonic(rows: list[dict], a: str, c: str) -> bool:
    """True when column ``c``, ordered by column ``a``, never rises or never falls (numbers
    only)."""
    pairs = sorted(((r.get(a), r.get(c)) for r in rows), key=lambda p: _sort_key(p[0]))
    ys = [p[1] for p in pairs]
    if not all(isinstance(y, (int, float)) for y in ys):
        return False
    up = all(y2 >= y1 for y1, y2 in zip(ys, ys[1:]))
    down = all(y2 <= y1 for y1, y2 in zip(ys, ys[1:]))
    return up or down


def find_axes(rows: list[dict], value_columns: list[str], meta: dict
              ) -> tuple[list[Axis], dict, dict]:
    """``(axes, constants, derived)`` of a sweep's ``rows``, from the store's
    ``value_columns`` (axes first) and its ``meta`` (see the module docstring):
    the :class:`Axis` list, ``{key: value}`` of the columns with one value, and
    ``{key: axis it follows}`` ("" when a store's ``meta['axes']`` names the axes
    and a column follows none of them)."""
    constants: dict = {}
    derived: dict = {}
    named = None
    if meta.get("axes"):
        try:
            named = list(json.loads(meta["axes"]))
        except (ValueError, TypeError):
            named = None
    kept: list[str] = []
    n = len(rows)
    for c in value_columns:
        vals = [r.get(c) for r in rows]
        if len(set(map(repr, vals))) <= 1:
            constants[c] = vals[0] if vals else None
            continue
        if named is not None:
            if c in named:
                kept.append(c)
            else:
                derived[c] = next((a for a in kept if _function_of(rows, a, c)), "")
            continue
        follows = None
        for a in kept:
            levels = len(set(map(repr, (r.get(a) for r in rows))))
            if _function_of(rows, a, c) and (levels < n or _monotonic(rows, a, c)):
                follows = a
                break
        if follows is None:
            kept.append(c)
        else:
            derived[c] = follows
    axes = [_make_axis(a, [r.get(a) for r in rows],
                       tuple(k for k, v in derived.items() if v == a)) for a in kept]
    scenes = {(r["scene_index"], r["scene"]) for r in rows}
    if len(scenes) > 1:
        axes.append(_make_axis("scene", [r["scene"] for r in
                                         sorted(rows, key=lambda r: r["scene_index"])]))
    return axes, constants, derived


def as_written(rows: list[dict], value_columns: list[str]) -> None:
    """Boolean config values as ``true``/``false`` again (SQLite stores them as 1/0).

    In place: a value column of a boolean config key (``rdp.culling``) holding 0
    or 1 gets False or True, so every table, label and tooltip shows what the
    file said."""
    bools = [c for c in value_columns if _kind(c) == "bool"]
    for r in rows:
        for c in bools:
            v = r.get(c)
            if isinstance(v, int) and not isinstance(v, bool) and v in (0, 1):
                r[c] = bool(v)


def results_from_rows(source: str, meta: dict, rows: list[dict]) -> SweepResults:
    """A :class:`SweepResults` of rows already read (``source`` names where from):
    booleans as written, the axes found over the done rows (over every row when
    none is done).  The value columns are ``meta['value_columns']`` (JSON), else
    the rows' dotted columns."""
    try:
        value_columns = list(json.loads(meta.get("value_columns", "[]")))
    except ValueError:
        value_columns = []
    if not value_columns and rows:
        from ...sweep.store import FIXED_COLUMNS
        value_columns = [c for c in rows[0] if "." in c and c not in FIXED_COLUMNS]
    as_written(rows, value_columns)
    basis = [r for r in rows if r["status"] == "done"] or rows
    axes, constants, derived = find_axes(basis, value_columns, meta)
    return SweepResults(source=source, meta=meta, rows=rows, value_columns=value_columns,
                        axes=axes, constants=constants, derived=derived)


def load_results(folder: Path, limit: Optional[int] = None) -> SweepResults:
    """Read ``folder/results.sqlite`` (read only, through :class:`dse.sweep.store.Store`)
    into a :class:`SweepResults`.  InputError when the folder has no store, the store
    has no point, or it has more than ``limit`` points."""
    from ...errors import InputError
    from ...sweep.store import Store
    store = Store.open_existing(Path(folder))
    try:
        cols = store.columns()
        rows = [dict(zip(cols, r)) for r in store.rows(cols)]
        meta = store.meta()
    finally:
        store.close()
    if not rows:
        raise InputError("holds no finished points yet", source=str(folder),
                         fix="run the sweep first (dse sweep FILE --out DIR)")
    if limit is not None and len(rows) > limit:
        raise InputError(f"holds {len(rows):,} points, more than the report's limit of "
                         f"{limit:,}", source=str(folder), fix="give --max-points N")
    return results_from_rows(str(folder), meta, rows)
