"""Run the stress matrix and write ``reports/stress/README.md`` and ``stress.json``.

``stress.json`` holds every category's summary (:func:`dse.stress.matrix.run_category`)
and the load sweep's figures; ``README.md`` is the same as a report for a reader.
A run is healthy when ``broken`` is 0 (``dse stress`` exits 1 otherwise).
"""

from __future__ import annotations

import json
from pathlib import Path

from ..io.atomic import atomic_write
from .matrix import CATEGORIES, run_category

__all__ = ["run_stress", "write_report"]


def run_stress(categories=None, load: bool = True, progress=print) -> dict:
    """Every category of the matrix (or those named in ``categories``), then the
    100,000-point load sweep unless ``load`` is off; ``progress`` gets one message per
    step.  The result: ``categories`` (their summaries), ``load_sweep`` and ``broken``,
    the number of broken cases (a failed load sweep counts as one)."""
    out = {"categories": []}
    for name in categories or CATEGORIES:
        progress(f"stress: {name} ...")
        out["categories"].append(run_category(name))
    if load:
        from .load import load_sweep_check
        progress("stress: 100,000-point analytic sweep (--jobs 2) ...")
        out["load_sweep"] = load_sweep_check()
    out["broken"] = sum(c["broken"] for c in out["categories"]) + (
        0 if not load or _load_ok(out["load_sweep"]) else 1)
    return out


def _load_ok(r: dict) -> bool:
    """The load sweep exited 0 and stored every point once, done."""
    return r["exit"] == 0 and r["rows"] == r["distinct_points"] == r["done"] == r["points"]


def _mib(b: int) -> str:
    """Bytes as whole MiB."""
    return f"{b / 2**20:,.0f} MiB"


def _category_lines(res: dict) -> list[str]:
    """The table of categories and the total of broken cases, then one line per broken
    or refused case."""
    lines = ["| category | tried | held | refused | broken | wall s |",
             "|---|---:|---:|---:|---:|---:|"]
    for c in res["categories"]:
        lines.append(f"| {c['category']} | {c['tried']} | {c['held']} | {c['refused']} | "
                     f"{c['broken']} | {c['wall_s']} |")
    lines += ["", f"**Broken cases: {res['broken']}.**", ""]
    for c in res["categories"]:
        for f in c["failures"]:
            lines.append(f"- BROKEN {c['category']}: {f['case']}: {f['why']}")
        for f in c["refusals"]:
            lines.append(f"- refused ({c['category']}): {f['case']}: `{f['why']}`")
    return lines


def _fixed_point_lines(fp: dict) -> list[str]:
    """The fixed-point error table beside its bound (the ``fixed_point`` category)."""
    lines = ["", "## Fixed-point compositing error", "",
             "Max |pixel error| of the b-bit VCP (LUT words of the same b bits) against "
             "the exact float64 composite of the same LUT words, on a rod n voxels long "
             "seen along its length (every ray composites about n real samples); "
             "bound B(n, b) = (n - 1) u (1 + n u), u = 1/(2^b - 1).", "",
             "| bits | n | depth | samples/ray | tree error | sequential error | "
             "tree vs sequential | bound B | tree error / u |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in fp["table"]:
        u = 1 / ((1 << r["bits"]) - 1)
        lines.append(f"| {r['bits']} | {r['n']} | {r['depth']} | {r['max_samples']} | "
                     f"{r['tree_vs_exact']:.3g} | {r['sequential_vs_exact']:.3g} | "
                     f"{r['tree_vs_sequential']:.3g} | {r['bound']:.3g} | "
                     f"{r['tree_vs_exact'] / u:.2f} |")
    return lines


def _too_large_lines(tl: dict) -> list[str]:
    """How each request too large for memory was refused (the ``too_large`` category)."""
    lines = ["", "## Requests too large for memory", "",
             "| request | exit | s | traced bytes before refusing | message |",
             "|---|---:|---:|---:|---|"]
    for r in tl["cases"]:
        msg = r["message"].replace("|", "\\|")
        lines.append(f"| {r['case']} | {r['exit']} | {r['seconds']} | "
                     f"{r['peak_traced_bytes']:,} | {msg} |")
    return lines


def _load_lines(ld: dict) -> list[str]:
    """The load sweep's rows, rate and memory (:func:`dse.stress.load.load_sweep_check`)."""
    return ["", "## Load: 100,000-point analytic sweep", "",
            f"`dse sweep --jobs {ld['jobs']}` (100 x 100 x 10 grid, 64 x 48 screens): "
            f"exit {ld['exit']}, {ld['rows']:,} rows, {ld['distinct_points']:,} distinct "
            f"points, {ld['done']:,} done, in {ld['wall_s']} s "
            f"({ld['points_per_s']:,} points/s).", "",
            f"- peak summed RSS of the sweep process and its workers: "
            f"{_mib(ld['peak_rss_tree_bytes'])} (pages shared between processes are counted in each)",
            f"- largest single process peak RSS (getrusage RUSAGE_CHILDREN): "
            f"{_mib(ld['largest_process_peak_rss_bytes'])}",
            f"- summed RSS, first vs last quarter of the run: "
            f"{_mib(ld['rss_first_quarter_bytes'])} vs {_mib(ld['rss_last_quarter_bytes'])}",
            "- summed RSS by tenth of the run: "
            + ", ".join(_mib(b) for b in ld["rss_by_tenth_bytes"])]


def markdown(res: dict) -> str:
    """reports/stress/README.md of a stress result ``res`` (:func:`run_stress`'s): what the
    outcomes mean, the category table, then the fixed-point, too-large and load sections
    of the categories that ran."""
    lines = ["# Stress report", "",
             "Written by `dse stress` (`python -m dse.stress`); how the cases and the bound are "
             "chosen: [docs/stress.md](../../docs/stress.md).  *held*: a valid answer that "
             "passed its checks, or, in `bad_input` and `too_large`, a clean one-line refusal "
             "with exit status 2 (the expected outcome there); *refused*: a clean InputError "
             "where an answer was possible; *broken*: a NaN, a range or bound violation, a "
             "traceback or a wrong exit status.", ""]
    lines += _category_lines(res)
    by_name = {c["category"]: c for c in res["categories"]}
    if "fixed_point" in by_name:
        lines += _fixed_point_lines(by_name["fixed_point"])
    if "too_large" in by_name:
        lines += _too_large_lines(by_name["too_large"])
    if res.get("load_sweep"):
        lines += _load_lines(res["load_sweep"])
    return "\n".join(lines) + "\n"


def write_report(res: dict, folder: Path) -> None:
    """Write ``res`` as ``folder/stress.json`` and ``folder/README.md``, each whole or not at
    all."""
    atomic_write(folder / "stress.json", json.dumps(res, indent=1, sort_keys=True) + "\n")
    atomic_write(folder / "README.md", markdown(res))
