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
from ..data.inputs import find_bench, read_predictive, read_search
from ..data.results import load_results
from ..document.write import write_report
from ..figures import FORMATS
from .compose import ReportInputs, sweep_document
from .replay import trace_chosen_point

__all__ = ["report_sweep", "MAX_POINTS"]

#: Stored points a report reads at most.
MAX_POINTS = 200_000


def report_sweep(folder: Path, out_dir: Optional[Path] = None, *, fmt: str = "png",
                 point: Optional[int] = None, timeline: bool = True,
                 bench: Optional[Path] = None, calibrations: Sequence[Path] = (),
                 sweep_file: Optional[Path] = None,
                 progress: Optional[Callable[[str], None]] = None) -> list[Path]:
    """Write the report of the sweep (or search) stored in ``folder``; returns the paths
    written (figures, ``report.md``, then ``index.html``).

    ``out_dir`` defaults to ``folder/report``; ``fmt`` is the figure format ("png" or
    "svg"); ``point`` is the point_index to trace for the pipeline timeline (default:
    the median frame time, :func:`.replay.choose_point`), ``timeline=False`` leaves the
    timeline out (then nothing is computed); ``bench`` is a benchmark folder or
    file (default ``reports/bench`` when it exists); ``calibrations`` are ``dse
    calibrate`` folders (a ``predictive.json`` in ``folder`` is shown too);
    ``sweep_file`` rebuilds a scene file's geometry for the timeline; ``progress``
    gets a line per stage.  InputError for a bad format, store, point, benchmark or
    calibration."""
    say = progress or (lambda m: None)
    if fmt not in FORMATS:
        raise InputError(f"must be one of {', '.join(FORMATS)}", source="--format", value=fmt)
    folder = Path(folder)
    out = Path(out_dir) if out_dir is not None else folder / "report"
    say(f"reading {folder} ...")
    res = load_results(folder, MAX_POINTS)
    inp = ReportInputs(fmt=fmt)
    inp.bench, inp.bench_files = find_bench(bench)
    found = [folder / "predictive.json"] if (folder / "predictive.json").is_file() else []
    for c in list(calibrations) + found:
        doc = read_predictive(Path(c))
        if doc is None and Path(c) not in found:
            raise InputError("has no predictive.json (a dse calibrate output folder)",
                             source="--calibration", value=str(c))
        if doc is not None:
            inp.predictive.append(doc)
    inp.search = read_search(folder)
    # Every input is read (and a bad one refused) before the one computation.
    if timeline:
        inp.replay, inp.replay_problem = trace_chosen_point(res, point, sweep_file, say)
    else:
        inp.replay_problem = "left out (--no-timeline)"
    say("drawing ...")
    doc = sweep_document(res, inp)
    return write_report(doc, out, "report.md")
