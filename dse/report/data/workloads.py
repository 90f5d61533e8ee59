"""Workloads apart from designs: which points answer the same rendering question.

A workload is what the machine is asked to render: a scene (its volume, view
and screen).  A design is the machine.  Points of different workloads are
never compared: a smaller volume is both cheaper and faster to render, so a
front or a median across workloads would only say that.

* Each scene of a sweep is a workload.
* The built-in standard view renders the whole n^3 volume, so its workload
  follows ``volume.n``: where ``volume.n`` varies, every value is a workload
  of its own (for a scene file, ``volume.n`` is the machine's capacity, a
  design parameter).

Within a workload, :func:`strata` splits the points by the levels of the
categorical axes (booleans such as ``rdp.culling``, strings such as
``vmu.interpolation``), so that summaries are given per level instead of as
medians over two populations.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from typing import Optional

from .results import Axis, SweepResults, results_from_rows

__all__ = ["Workload", "split_workloads", "strata", "Stratum", "MAX_STRATA", "FOLLOWS_N"]

#: The key the standard view's workload follows.
FOLLOWS_N = "volume.n"
#: Above this many level combinations, categorical axes are not split (too many panels).
MAX_STRATA = 6


@dataclass
class Workload:
    """One workload's points, as a results set of their own: its ``index`` and
    ``label`` in the report, its ``scene``, the standard view's ``n`` when the
    workload follows ``volume.n`` (else None), and its ``results``."""
    index: int
    label: str
    scene: str
    n: Optional[int]                  # the standard view's n when it follows volume.n
    results: SweepResults


def _n_of(row: dict) -> Optional[int]:
    """A row's ``volume.n``: its value column, else its config's (None when neither has one)."""
    v = row.get(FOLLOWS_N)
    if v is None:
        try:
            v = json.loads(row["config_json"])["volume"]["n"]
        except (KeyError, ValueError, TypeError):
            return None
    return int(v)


def split_workloads(res: SweepResults) -> tuple[list[Workload], bool]:
    """``(workloads, follows)``: the sweep's workloads in scene order, the standard
    view split by ``volume.n`` when that varies, and whether it did (so the report
    says which axis changes the workload)."""
    by_scene: dict[int, list[dict]] = {}
    for r in res.rows:
        by_scene.setdefault(r["scene_index"], []).append(r)
    out: list[Workload] = []
    follows = False
    for si in sorted(by_scene):
        rows = by_scene[si]
        name = rows[0]["scene"]
        ns = sorted({n for n in map(_n_of, rows) if n is not None})
        if name == "standard" and len(ns) > 1:
            follows = True
            for n in ns:
                sub = [r for r in rows if _n_of(r) == n]
                out.append(Workload(len(out), f"standard view, n = {n} ({n}³ volume)", name,
                                    n, results_from_rows(res.source, res.meta, sub)))
        else:
            label = "standard view" + (f", n = {ns[0]}" if ns else "") \
                if name == "standard" else name
            out.append(Workload(len(out), label, name, None,
                                results_from_rows(res.source, res.meta, rows)))
    return out, follows


@dataclass(frozen=True)
class Stratum:
    """The points at one combination of categorical levels: its ``label``
    ("rdp.culling = true, vmu.interpolation = discrete"), the ``values`` (one per
    split axis) and the ``rows``."""
    label: str                         # "rdp.culling = true, vmu.interpolation = discrete"
    values: tuple                      # one value per split axis
    rows: tuple


def split_axes(axes: list[Axis], exclude: tuple[str, ...] = ()) -> list[Axis]:
    """The categorical axes of ``axes`` that summaries split by (not the scene, not ``exclude``)."""
    return [a for a in axes if a.kind == "categorical" and a.key != "scene"
            and a.key not in exclude]


def strata(res: SweepResults, rows: list[dict], exclude: tuple[str, ...] = ()
           ) -> list[Stratum]:
    """Rows by combination of the categorical axes' levels; [] when there are none or
    more than ``MAX_STRATA`` combinations."""
    axes = split_axes(res.axes, exclude)
    if not axes:
        return []
    combos = list(itertools.product(*(a.values for a in axes)))
    if len(combos) > MAX_STRATA:
        return []
    out = []
    for combo in combos:
        members = tuple(r for r in rows if all(r.get(a.key) == v for a, v in zip(axes, combo)))
        if members:
            label = ", ".join(f"{a.key} = {a.label_of(v)}" for a, v in zip(axes, combo))
            out.append(Stratum(label, combo, members))
    return out
