"""The one computation a sweep report makes: the event model re-run on one chosen point,
traced ray by ray for the pipeline Gantt chart.

Everything else in a report comes from the stored results.  A point's scene
is rebuilt for it: the standard view from the point's own n, a scene file
from the sweep file recorded in the store (only when that file still
describes the same sweep, i.e. its identity matches the store's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ...errors import InputError
from ..data.results import SweepResults
from ..data.timeline import GANTT_RAYS, Window, trace_window

__all__ = ["Replay", "choose_point", "resolve_scene", "replay_point"]


@dataclass(frozen=True)
class Replay:
    """A traced point: its row, the windows to draw and what they are."""
    row: dict
    windows: tuple[tuple[Window, str], ...]
    note: str


def _standard(row: dict) -> bool:
    return row["scene"] == "standard"


def choose_point(results: SweepResults, index: Optional[int] = None,
                 resolvable=None) -> Optional[dict]:
    """The point to trace: ``index`` if given, else the median frame time among the
    points whose scene can be rebuilt (standard view first)."""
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
    """(scene config or None for the standard view, base folder) or raise LookupError."""
    if _standard(row):
        return None, None
    from ...sweep.spec import load_sweep
    path = Path(sweep_file or results.meta.get("sweep_file") or "")
    if not path.is_file():
        raise LookupError(f"the sweep file {path} is not at hand, so scene "
                          f"{row['scene']!r} cannot be rebuilt")
    spec = load_sweep(path)
    if spec.identity != results.meta.get("identity"):
        raise LookupError(f"{path} no longer describes the stored sweep")
    entry = spec.scenes[row["scene_index"]]
    return entry.config, (Path(entry.base_dir) if entry.base_dir else None)


def replay_point(row: dict, scene=None, base_dir: Optional[Path] = None,
                 rays: int = GANTT_RAYS) -> Replay:
    """Trace the first rays and a window in the middle of the frame of a stored point."""
    from ...geometry.view import resolve_geometry
    from ...machine.dispatch import ray_stream
    from ...config.machine import MachineConfig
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
