"""Resources of the twin fitted to the cost measures' laws, and the FPGA cost of a config.

Each unit's resource r (LUT4s, flip-flops, 18-kbit BRAMs, DSP blocks) measured at several
n is fitted by least squares to r(n) = a + b x(n), x the unit's part count law:
RDP and SP 1 (a constant), PVM 3n (banks), LUT n (tables), VCP n - 1 (nodes), FIFOs n
(their width grows with the n samples they carry), and ``top`` 1: what no unit holds (the
frame's control, the counters and the host bus, ``dse.rtl.shell``), the synthesis's
total less its units.  The fit's error is the largest
relative residual over the measured points.  ``fit_resources`` is pure; the committed fit
(``reports/rtl/fit.json``) is read by :func:`load_fit`.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import numpy as np

from ..io.shipped import rtl_results_dir

__all__ = ["LAWS", "fit_resources", "fpga_cost", "holdout", "load_fit", "FIT_PATH", "RESOURCES",
           "fpga_fields"]

RESOURCES = ("luts", "ffs", "brams", "dsps")
#: The part count each unit's resources scale with (the cost measures' laws).
LAWS = {"rdp": ("1", lambda n: 1.0), "pvm": ("3n banks", lambda n: 3.0 * n),
        "lut": ("n tables", lambda n: float(n)), "vcp": ("n - 1 nodes", lambda n: n - 1.0),
        "sp": ("1", lambda n: 1.0), "fifo": ("n samples wide", lambda n: float(n)),
        "top": ("1", lambda n: 1.0)}
FIT_PATH = rtl_results_dir() / "fit.json"
#: Bytes of one 18-kbit ECP5 block RAM (DP16KD) at 8-bit width: 2048 x 9 bits.
BRAM_BYTES = 2048


#: The smallest bank (voxels) Yosys puts in block RAM: measured, a bank of 8 x 8 = 64 voxels
#: (n = 8) went to distributed RAM (LUTs) and one of 16 x 16 = 256 (n = 16) to a DP16KD.
BRAM_MIN_BANK = 256


def pvm_bram_law(n: int) -> float:
    """Block RAMs of the banks: 3n banks of n^2 bytes (n^3 bytes per axis), each in
    ceil(n^2 / 2048) blocks: 3n from n = 16 (smaller banks are distributed RAM, 0 blocks)
    up to n = 45, then the memory's 3n^3 / 2048."""
    if n * n < BRAM_MIN_BANK:
        return 0.0
    return 3.0 * n * -(-n * n // BRAM_BYTES)


def _law(unit: str, res: str):
    """(the law's words, x(n)) of ``unit``'s resource ``res``: :data:`LAWS`, but the PVM's
    block RAMs follow :func:`pvm_bram_law`."""
    if unit == "pvm" and res == "brams":
        return "3n ceil(n^2 / 2048) blocks from n = 16", pvm_bram_law
    return LAWS[unit]


def _with_top(synth: dict) -> dict:
    """``synth``'s units with ``top``: the total less every unit's (what no unit holds)."""
    units = dict(synth["units"])
    if "top" not in units:
        total = synth.get("total")
        units["top"] = {r: (total[r] - sum(units[u][r] for u in units)) if total else 0
                        for r in RESOURCES}
    return units


def fit_resources(points: dict) -> dict:
    """``points``: {n: synth dict with "units"} (``synth.synthesize``'s result); returns
    {"n": the measured n, "units": {unit: {"law", resource: {"a", "b", "max_rel_error",
    "law"}}}}: per unit and resource the least-squares a + b x(n), the law, and the
    largest relative residual (a constant law's a is the mean)."""
    ns = sorted(int(n) for n in points)
    units = {n: _with_top(points[n]) for n in ns}
    out = {}
    for unit in LAWS:
        per = {}
        for res in RESOURCES:
            law, fx = _law(unit, res)
            y = np.array([units[n][unit][res] for n in ns], dtype=np.float64)
            x = np.array([fx(n) for n in ns])
            if np.ptp(x) == 0:                     # a constant law: the mean
                a, b = float(y.mean()), 0.0
            else:
                b, a = np.polyfit(x, y, 1)
            pred = a + b * x
            err = float(np.max(np.abs(pred - y) / np.maximum(y, 1.0)))
            per[res] = {"a": float(a), "b": float(b), "max_rel_error": err, "law": law}
        out[unit] = {"law": LAWS[unit][0], **per}
    fit = {"n": ns, "units": out}
    # The totals' error at the measured n: every unit's fitted count against the
    # synthesis's total (the units' residuals partly cancel; a unit of a few DSP blocks
    # can be off by 100 % and the total by 1 %).
    fit["total_max_rel_error"] = {}
    for res in RESOURCES:
        worst = 0.0
        for n in ns:
            meas = sum(units[n][u][res] for u in LAWS)
            pred = _predict(n, fit, res)
            worst = max(worst, abs(pred - meas) / max(meas, 1.0))
        fit["total_max_rel_error"][res] = round(worst, 4)
    return fit


def _predict(n: int, fit: dict, res: str) -> float:
    """The fit's total of resource ``res`` at ``n``: every unit's a + b x(n), none below 0."""
    return sum(max(0.0, fit["units"][u][res]["a"] + fit["units"][u][res]["b"] * _law(u, res)[1](n))
               for u in LAWS if u in fit["units"])


def fpga_cost(n: int, fit: dict) -> dict:
    """Fitted fpga_luts, fpga_ffs, fpga_brams, fpga_dsps of a machine of n planes (rounded
    up), with the fit's error (``fit_max_rel_error``: the largest relative residual of any
    unit; ``fit_total_max_rel_error``: of the totals at the measured n, None for a fit
    without them) and how far n lies beyond the measured ones."""
    out = {}
    errs = {}
    totals = {}
    for res in RESOURCES:
        worst = max(fit["units"][u][res]["max_rel_error"] for u in LAWS if u in fit["units"])
        out[f"fpga_{res}"] = int(np.ceil(_predict(n, fit, res) - 1e-6))  # (float sums)
        errs[f"fpga_{res}"] = round(worst, 4)
        if "total_max_rel_error" in fit:
            totals[f"fpga_{res}"] = fit["total_max_rel_error"][res]
    out["fit_max_rel_error"] = errs
    out["fit_total_max_rel_error"] = totals or None
    out["fit_n"] = fit["n"]
    out["extrapolated"] = n > max(fit["n"])
    return out


def holdout(points: dict) -> dict:
    """The extrapolation's error measured: fit ``points`` (as :func:`fit_resources`) without
    the largest n and predict its totals.  Returns {"n", "fit_n", "predicted", "measured",
    "rel_error"} (per resource; rel_error = predicted / measured - 1)."""
    top = max(points)
    sub = fit_resources({n: v for n, v in points.items() if n != top})
    pred = fpga_cost(top, sub)
    measured = dict(points[top]["total"])
    return {"n": top, "fit_n": sub["n"],
            "predicted": {r: pred[f"fpga_{r}"] for r in RESOURCES}, "measured": measured,
            "rel_error": {r: round(pred[f"fpga_{r}"] / max(measured[r], 1) - 1, 4)
                          for r in RESOURCES}}


def load_fit(path: Path = FIT_PATH) -> dict | None:
    """The fit stored at ``path`` (the committed one by default), or None when there is
    none or it is not JSON.  Read once per path and modification time: every
    ``dse.api.simulate`` asks for it, and the same dict is given to every caller (do not
    change it)."""
    p = Path(path)
    try:
        stamp = p.stat().st_mtime_ns
    except OSError:
        return None
    return _read_fit(p, stamp)


@functools.lru_cache(maxsize=8)
def _read_fit(path: Path, stamp: int) -> dict | None:
    """``path``'s JSON, cached by the path as given and ``stamp``, its modification time
    (a stat a call; resolving the path as well would cost about as much as reading it)."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def fpga_fields(cfg, path: Path = FIT_PATH):
    """(the four fpga_* counts, the fit's error and range) for ``dse simulate --json``, from
    the committed fit; None without one.  Per pipeline, times ``pvm.count``."""
    fit = load_fit(path)
    if fit is None:
        return None
    c = fpga_cost(cfg.volume.n, fit)
    k = cfg.pvm.count
    counts = {key: c[key] * k for key in ("fpga_luts", "fpga_ffs", "fpga_brams", "fpga_dsps")}
    info = {"max_rel_error": c["fit_max_rel_error"],
            "total_max_rel_error": c["fit_total_max_rel_error"], "measured_n": c["fit_n"],
            "extrapolated": c["extrapolated"], "source": "reports/rtl/fit.json",
            "device": fit.get("device"), "note": "Lattice ECP5 resources of the "
            "register-transfer twin as python -m dse.bench.rtl builds it (discrete model, a "
            "test per pixel, the model's FIFO depths) fitted to the part-count laws at the "
            "measured n; not of this config's interpolation or culling (docs/rtl.md: BRAMs "
            "do not extrapolate past n = 32, the memory does)"}
    if "holdout" in fit:
        info["holdout_rel_error"] = fit["holdout"]["rel_error"]
        info["holdout_n"] = fit["holdout"]["n"]
    return counts, info
