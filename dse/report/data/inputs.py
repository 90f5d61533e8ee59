"""Optional inputs of a report besides the sweep: benchmark and calibration results.

The readers accept what their producers write and a little more, since the
benchmark's format is young:

* **Benchmark** (``dse bench``, ``reports/bench/``): every JSON file in the
  folder (or the one file given) is searched for records, dicts with a tier
  (``tier``, ``fidelity`` or ``method``, or the record is the value of a key
  named after a tier, as in ``summary.json``'s points), a run time (``wall_s``, ``run_s``,
  ``time_s``, ``seconds``, ``per_point_s``, ``mean_s``, ``median_s``, or the
  same in ms) and an error against the event model (``rel_error``,
  ``relative_error``, ``max_rel_error``, ``error_rel``, ``rel_err``,
  ``error``).  Records without all three are skipped.
* **Calibration** (``dse calibrate``): ``predictive.json`` with its
  ``observations`` and ``predict.points`` bands.

Reading is the only I/O here; the records are returned as plain dicts.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Iterator, Optional

__all__ = ["bench_records", "read_bench", "read_predictive", "RUN_KEYS", "ERROR_KEYS"]

TIER_KEYS = ("tier", "fidelity", "method")
RUN_KEYS = ("wall_s", "run_s", "time_s", "seconds", "per_point_s", "mean_s", "median_s",
            "wall_time_s", "run_time_s")
ERROR_KEYS = ("rel_error", "relative_error", "max_rel_error", "error_rel", "rel_err",
              "abs_rel_error", "error")


def _num(v: Any) -> Optional[float]:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    return None


def _walk(data: Any) -> Iterator[dict]:
    if isinstance(data, dict):
        yield data
        for v in data.values():
            yield from _walk(v)
    elif isinstance(data, list):
        for v in data:
            yield from _walk(v)


def _run_and_error(d: dict, tier: str) -> tuple[Optional[float], Optional[float]]:
    run = next((_num(d.get(k)) for k in RUN_KEYS if _num(d.get(k)) is not None), None)
    if run is None:
        ms = next((_num(d.get(k[:-2] + "_ms")) for k in RUN_KEYS
                   if _num(d.get(k[:-2] + "_ms")) is not None), None)
        run = ms / 1e3 if ms is not None else None
    err = next((_num(d.get(k)) for k in ERROR_KEYS if _num(d.get(k)) is not None), None)
    if err is None and tier == "event":
        err = 0.0            # the reference: its error is zero by definition
    return run, err


def bench_records(data: Any, label: str = "") -> list[dict]:
    """``{tier, run_s, error, label}`` records found anywhere in parsed benchmark JSON.

    A record names its tier itself (``{"tier": "vector", "wall_s": ..., ...}``)
    or is the value of a tier's name in its point (``{"label": ..., "vector":
    {"wall_s": ..., "rel_error": ...}}``, as ``dse bench`` writes).
    """
    from ...tiers.dispatch import FIDELITIES
    out = []
    for d in _walk(data):
        name = d.get("point") if d.get("point") is not None else d.get("label", label)
        tier = next((d[k] for k in TIER_KEYS if isinstance(d.get(k), str)), None)
        if tier is not None:
            run, err = _run_and_error(d, tier)
            if run is not None and err is not None and run > 0:
                out.append({"tier": tier, "run_s": run, "error": err, "label": str(name)})
            continue
        for key, value in d.items():
            if key in FIDELITIES and isinstance(value, dict) and not any(
                    isinstance(value.get(k), str) for k in TIER_KEYS):
                run, err = _run_and_error(value, key)
                if run is not None and err is not None and run > 0:
                    out.append({"tier": key, "run_s": run, "error": err, "label": str(name)})
    return out


def read_bench(path: Path) -> tuple[list[dict], list[str]]:
    """(records, files read) from a benchmark JSON file or every ``*.json`` in a folder."""
    path = Path(path)
    files = sorted(path.glob("*.json")) if path.is_dir() else [path]
    records, used = [], []
    for f in files:
        try:
            data = json.loads(f.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        found = bench_records(data, f.stem)
        if found:
            records += found
            used.append(str(f))
    return records, used


def read_predictive(path: Path) -> Optional[dict]:
    """A calibration's ``predictive.json`` (a folder or the file), or None if absent."""
    path = Path(path)
    f = path / "predictive.json" if path.is_dir() else path
    if not f.is_file():
        return None
    try:
        data = json.loads(f.read_text(encoding="utf-8"))
    except ValueError:
        from ...errors import InputError
        raise InputError("is not valid JSON", source=str(f)) from None
    if not isinstance(data, dict):
        return None
    data = dict(data)
    data["_source"] = str(f)
    return data
