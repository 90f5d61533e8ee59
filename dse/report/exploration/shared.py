"""What every section of the sweep report shares: its inputs besides the results, and how
it writes a time and names a point."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from ..data.results import Axis, SweepResults
from ..text import fmt_num
from .replay import Replay

__all__ = ["ReportInputs", "ms", "describe", "values_text"]


@dataclass
class ReportInputs:
    """What a sweep report is made from besides the results: the figure format, the
    traced point (``replay``) or why there is none (``replay_problem``), the
    benchmark's records and files, parsed ``predictive.json`` documents, and a
    search's ``front.json`` and ``history.json`` (None for a sweep)."""
    fmt: str = "png"
    replay: Optional[Replay] = None
    replay_problem: str = ""
    bench: list = field(default_factory=list)
    bench_files: list = field(default_factory=list)
    predictive: list = field(default_factory=list)     # parsed predictive.json documents
    search: Optional[dict] = None     # front.json and history.json of a dse optimize folder


def ms(seconds: Optional[float]) -> str:
    """Seconds as milliseconds, 5 significant digits (``—`` for None)."""
    if seconds is None:
        return "—"
    return f"{seconds * 1e3:.5g}"


def describe(row: dict, results: SweepResults) -> str:
    """How the report names a point: ``point 17 (memory.cycle_ns = 100, scene standard)``,
    its values as written on each axis but the scene."""
    def shown(a, v) -> str:
        """A value as its axis writes it (or as a number when not one of its levels)."""
        return a.label_of(v) if v in a.values else fmt_num(v)
    parts = [f"{a.key} = {shown(a, row.get(a.key))}" for a in results.axes if a.key != "scene"]
    parts.append(f"scene {row['scene']}")
    return f"point {row['point_index']} ({', '.join(parts)})"


def values_text(a: Axis) -> str:
    """An axis's values for the question's table (a range for a continuous axis)."""
    if a.continuous:
        return (f"{len(a.values)} values from {a.labels[0]} to {a.labels[-1]} "
                "(continuous)")
    return ", ".join(a.labels)
