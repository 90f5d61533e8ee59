"""``dse report DIR``: read a sweep's results, trace one point, write the report.

    load_results(DIR) -> [replay one point] -> sweep_document -> write_report(OUT)

The only computation is the traced event run of one point for the pipeline
timeline (``timeline=False`` leaves it out).  The same results and inputs
give byte-identical files.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Optional, Sequence

from ...errors import InputError
from ..figures import FORMATS
from ..data.inputs import read_bench, read_predictive, read_search
from ..document.write import write_report
from .replay import choose_point, replay_point, resolve_scene
from ..data.results import load_results
from .compose import ReportInputs, sweep_document

__all__ = ["report_sweep", "DEFAULT_BENCH", "MAX_POINTS"]

#: Where ``dse bench`` writes; read when it exists and no --bench is given.
DEFAULT_BENCH = Path("reports/bench")
MAX_POINTS = 200_000


def _replay(res, point: Optional[int], sweep_file: Optional[Path], say) -> tuple:
    known: dict[int, bool] = {}

    def resolvable(row) -> bool:
        # One attempt per scene: every point of a scene shares its file.
        if row["scene_index"] not in known:
            try:
                resolve_scene(res, row, sweep_file)
                known[row["scene_index"]] = True
            except (LookupError, InputError):
                known[row["scene_index"]] = False
        return known[row["scene_index"]]
    row = choose_point(res, point, resolvable if point is None else None)
    if row is None:
        return None, "no finished point whose scene can be rebuilt (the sweep file is needed "\
                     "for scene files)"
    try:
        scene, base = resolve_scene(res, row, sweep_file)
    except (LookupError, InputError) as exc:
        return None, f"point {row['point_index']}'s scene cannot be rebuilt ({exc})"
    say(f"tracing point {row['point_index']} with the event model ...")
    return replay_point(row, scene, base), ""


def report_sweep(folder: Path, out_dir: Optional[Path] = None, *, fmt: str = "png",
                 point: Optional[int] = None, timeline: bool = True,
                 bench: Optional[Path] = None, calibrations: Sequence[Path] = (),
                 sweep_file: Optional[Path] = None,
                 progress: Optional[Callable[[str], None]] = None) -> list[Path]:
    """Write the report of the sweep in ``folder`` (default out: ``folder/report``)."""
    say = progress or (lambda m: None)
    if fmt not in FORMATS:
        raise InputError(f"must be one of {', '.join(FORMATS)}", source="--format", value=fmt)
    folder = Path(folder)
    out = Path(out_dir) if out_dir is not None else folder / "report"
    say(f"reading {folder} ...")
    res = load_results(folder, MAX_POINTS)
    inp = ReportInputs(fmt=fmt)
    if timeline:
        inp.replay, inp.replay_problem = _replay(res, point, sweep_file, say)
    else:
        inp.replay_problem = "left out (--no-timeline)"
    bench_path = bench if bench is not None else (DEFAULT_BENCH if DEFAULT_BENCH.exists()
                                                  else None)
    if bench_path is not None:
        if not Path(bench_path).exists():
            raise InputError("not found", source="--bench", value=str(bench_path))
        inp.bench, inp.bench_files = read_bench(Path(bench_path))
    found = [folder / "predictive.json"] if (folder / "predictive.json").is_file() else []
    for c in list(calibrations) + found:
        doc = read_predictive(Path(c))
        if doc is None and Path(c) not in found:
            raise InputError("has no predictive.json (a dse calibrate output folder)",
                             source="--calibration", value=str(c))
        if doc is not None:
            inp.predictive.append(doc)
    inp.search = read_search(folder)
    say("drawing ...")
    doc = sweep_document(res, inp)
    return write_report(doc, out, "report.md")
