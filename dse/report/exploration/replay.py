"""The one computation a sweep report makes: the event model re-run on one chosen point,
traced ray by ray for the pipeline Gantt chart.

Everything else in a report comes from the stored results.  A point's scene
is rebuilt for it: the standard view from the point's own n, a scene file
from the sweep file recorded in the store (only when that file
describes the same sweep, i.e. its identity matches the store's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

from ...errors import InputError
from ..data.results import SweepResults
from ..data.timeline import GANTT_RAYS, Window, trace_window

__all__ = ["Replay", "choose_point", "resolve_scene", "replay_point", "trace_chosen_point"]


@dataclass(frozen=True)
class Replay:
    """A traced point: its stored ``row``, the ``(window, title)`` pairs to draw (the
    first rays and the steady state; none when no ray meets the volume) and a
    ``note`` on how they were simulated ("" when from the frame's start)."""
    row: dict
    windows: tuple[tuple[Window, str], ...]
    note: str


def _standard(row: dict) -> bool:
    """True for a point of the built-in standard view (rebuilt from its own n)."""
    return row["scene"] == "standard"


def choose_point(results: SweepResults, index: Optional[int] = None,
                 resolvable=None) -> Optional[dict]:
    """The row to trace: the point ``index`` when given (InputError when it is not a
    point of the sweep or failed), else the median frame time among the done
    standard-view points or, without those, among the points ``resolvable`` accepts
    (None when there is none)."""
    done = results.done
    if index is not None:
        for r in results.rows:
            if r["point_index"] == index:
                if r not in done:
                    raise InputError("is a failed point: it has no timing to show",
                                     source="--point", value=index)
                return r
        raise InputError("is not a point of this sweep", source="--point", value=index,
                         fix=f"give a point_index between {results.rows[0]['point_index']} "
                             f"and {results.rows[-1]['point_index']}")
    pool = [r for r in done if _standard(r)] or \
        [r for r in done if resolvable is not None and resolvable(r)]
    if not pool:
        return None
    pool.sort(key=lambda r: (r["frame_time_s"], r["point_index"]))
    return pool[len(pool) // 2]


def resolve_scene(results: SweepResults, row: dict, sweep_file: Optional[Path] = None):
    """``(scene config, base folder)`` of ``row`` to rebuild its geometry: ``(None,
    None)`` for the standard view; for a scene file, the entry of the sweep file
    (``sweep_file``, else the path the store records).  LookupError when that file is
    not at hand or does not describe the stored sweep (its identity differs)."""
    if _standard(row):
        return None, None
    from ...sweep.spec import load_sweep
    path = Path(sweep_file or results.meta.get("sweep_file") or "")
    if not path.is_file():
        raise LookupError(f"the sweep file {path} is not at hand, so scene "
                          f"{row['scene']!r} cannot be rebuilt")
    spec = load_sweep(path)
    if spec.identity != results.meta.get("identity"):
        raise LookupError(f"{path} describes another sweep (its identity is not the store's)")
    entry = spec.scenes[row["scene_index"]]
    return entry.config, (Path(entry.base_dir) if entry.base_dir else None)


def replay_point(row: dict, scene=None, base_dir: Optional[Path] = None,
                 rays: int = GANTT_RAYS) -> Replay:
    """Trace the stored point ``row`` with the event model (:mod:`dse.report.data.timeline`):
    its first ``rays`` rays and ``rays`` in the middle of the frame (the steady state,
    when the frame has that many).  ``scene`` and ``base_dir`` come from
    :func:`resolve_scene`.  Returns the :class:`Replay`."""
    from ...config.machine import MachineConfig
    from ...geometry.view import resolve_geometry
    from ...machine.dispatch import ray_stream
    from ...machine.timing import machine_timing
    cfg = MachineConfig.model_validate_json(row["config_json"])
    geom = resolve_geometry(cfg, scene, row["scene"], base_dir)
    stream = ray_stream(cfg, geom)
    timing = machine_timing(cfg)
    if stream.dispatched == 0:
        return Replay(row, (), "no ray of this point meets the volume: nothing to draw")
    first = trace_window(timing, stream, 0, rays)
    mid = stream.dispatched // 2
    windows = [(first, f"the first {first.count} rays of the frame")]
    if mid >= rays:
        steady = trace_window(timing, stream, mid, rays)
        how = "" if steady.exact else f", after a warm-up of {steady.warmup:,} rays"
        windows.append((steady, f"steady state: rays {mid:,} to {mid + steady.count - 1:,} "
                                f"of {stream.dispatched:,} (labelled 0 to "
                                f"{steady.count - 1}){how}"))
    note = "" if all(w.exact for w, _ in windows) else \
        "the middle window was simulated after a warm-up from an empty pipeline"
    return Replay(row, tuple(windows), note)


def trace_chosen_point(res: SweepResults, point: Optional[int], sweep_file: Optional[Path],
                       say: Callable[[str], None]) -> tuple[Optional[Replay], str]:
    """``(replay, problem)`` for the sweep report's timeline: the point ``point`` (or the
    one :func:`choose_point` picks among those whose scene can be rebuilt) traced, and
    "" as the problem; or None and a sentence saying why no point can be traced.
    ``say`` gets a progress line."""
    resolved: dict[int, object] = {}

    def scene_of(row):
        """:func:`resolve_scene` of ``row``, or the error that stops it, tried once per
        scene (every point of a scene shares its file)."""
        if row["scene_index"] not in resolved:
            try:
                resolved[row["scene_index"]] = resolve_scene(res, row, sweep_file)
            except (LookupError, InputError) as exc:
                resolved[row["scene_index"]] = exc
        return resolved[row["scene_index"]]

    def resolvable(row) -> bool:
        """True when ``row``'s scene can be rebuilt."""
        return not isinstance(scene_of(row), Exception)
    row = choose_point(res, point, resolvable if point is None else None)
    if row is None:
        return None, "no finished point whose scene can be rebuilt (the sweep file is needed "\
                     "for scene files)"
    found = scene_of(row)
    if isinstance(found, Exception):
        return None, f"point {row['point_index']}'s scene cannot be rebuilt ({found})"
    scene, base = found
    say(f"tracing point {row['point_index']} with the event model ...")
    return replay_point(row, scene, base), ""
