"""A report's inputs besides the sweep's points: the benchmark, a calibration, a search.

* **Benchmark**: ``summary.json`` as ``dse bench`` writes it (``reports/bench/``,
  :mod:`dse.bench.report`).  Its ``points`` list holds one dict per design
  point with a ``label`` and, under each tier's name, that tier's ``wall_s``
  (run time per frame question, s) and ``rel_error`` (against the event tier,
  whose own error is 0 by definition).
* **Calibration**: ``predictive.json`` of ``dse calibrate``, with its
  ``observations`` and ``predict.points`` bands.
* **Search**: ``front.json`` and ``history.json`` of ``dse optimize``.

Reading is the only I/O here; everything is returned as plain dicts and lists.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

from ...errors import InputError
from .results import is_number

__all__ = ["DEFAULT_BENCH", "bench_records", "read_bench", "find_bench", "read_predictive",
           "read_search"]

#: The file of a ``dse bench`` folder that reports read.
BENCH_FILE = "summary.json"
#: Where ``dse bench`` writes, under the current folder; read when no benchmark is given.
DEFAULT_BENCH = Path("reports/bench")


def bench_records(summary: dict) -> list[dict]:
    """``{"tier", "run_s", "error", "label"}`` for every tier of every point of a parsed
    ``summary.json``, in file order; a tier without a positive run time or an error
    (a tier that failed on that point) is left out."""
    from ...tiers.dispatch import FIDELITIES
    out = []
    for point in summary.get("points") or []:
        for tier, r in point.items():
            if tier not in FIDELITIES or not isinstance(r, dict):
                continue
            run = r.get("wall_s")
            err = 0.0 if tier == "event" else r.get("rel_error")
            if is_number(run) and run > 0 and is_number(err):
                out.append({"tier": tier, "run_s": float(run), "error": float(err),
                            "label": str(point.get("label", ""))})
    return out


def read_bench(path: Path) -> tuple[list[dict], list[str]]:
    """``(records, files read)`` of a ``dse bench`` folder (its :data:`BENCH_FILE`) or of
    one such file; ``([], [])`` when it is missing, is not JSON or holds no record."""
    path = Path(path)
    f = path / BENCH_FILE if path.is_dir() else path
    try:
        data = json.loads(f.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return [], []
    records = bench_records(data) if isinstance(data, dict) else []
    return (records, [str(f)]) if records else ([], [])


def find_bench(path: Optional[Path] = None) -> tuple[list[dict], list[str]]:
    """:func:`read_bench` of ``path``, or of :data:`DEFAULT_BENCH` when ``path`` is None
    (``([], [])`` when that does not exist either).  InputError (source ``--bench``) when
    a given ``path`` does not exist."""
    if path is None:
        return read_bench(DEFAULT_BENCH) if DEFAULT_BENCH.exists() else ([], [])
    if not Path(path).exists():
        raise InputError("not found", source="--bench", value=str(path))
    return read_bench(Path(path))


def read_predictive(path: Path) -> Optional[dict]:
    """A calibration's ``predictive.json`` (given as its folder or the file) as a dict
    with ``_source`` (the file read) added; None when there is no such file or it is not a
    JSON object; InputError when it is not valid JSON."""
    path = Path(path)
    f = path / "predictive.json" if path.is_dir() else path
    if not f.is_file():
        return None
    try:
        data = json.loads(f.read_text(encoding="utf-8"))
    except ValueError:
        raise InputError("is not valid JSON", source=str(f)) from None
    if not isinstance(data, dict):
        return None
    data = dict(data)
    data["_source"] = str(f)
    return data


def read_search(folder: Path) -> Optional[dict]:
    """``{"front": ..., "history": ...}``, the parsed ``front.json`` and ``history.json``
    of a ``dse optimize`` folder; None when the folder has no ``front.json``.

    InputError when ``history.json`` is missing, a file is not valid JSON or has no
    ``workloads`` list."""
    f, h = Path(folder) / "front.json", Path(folder) / "history.json"
    if not f.is_file():
        return None
    out = {}
    for key, path in (("front", f), ("history", h)):
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError("is missing beside front.json (rerun dse optimize)",
                             source=str(path)) from None
        except ValueError:
            raise InputError("is not valid JSON (rerun dse optimize to rewrite it)",
                             source=str(path)) from None
        if not isinstance(data, dict) or not isinstance(data.get("workloads"), list):
            raise InputError("is not a dse optimize output (no workloads list)",
                             source=str(path))
        out[key] = data
    return out
