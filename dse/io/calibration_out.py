"""Writing a calibration's results: chain, summary, diagnostics, predictions, figures.

Every file is written to a temporary name in the output folder and renamed,
so a reader never sees half a file.  The chain archive is a ``.npz`` built
with fixed zip timestamps, so the same run gives the same bytes.

Files (in DIR):

- ``chain.npz``: chain (steps, walkers, ndim) in the keys' units, log_prob
  (steps, walkers), acceptance (walkers), start (walkers, ndim), parameters,
  seed, burn, thin, config_json (the resolved calibration and model);
- ``diagnostics.json``: the convergence figures and verdict;
- ``trace.png``: the walkers against step;
- ``run.json``: seed, version, wall time, the files written;

and only when the chain converged:

- ``summary.json``: parameter -> {median, q05, q95, q16, q84, q025, q975, ...};
- ``summary.md``, ``corner.png``, ``predictive.json`` and (with ``predict``)
  ``predictive.png``.

Outputs of an earlier run that this run does not produce are removed, so a
refused run never leaves the ``summary.json`` of another run behind.
"""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np

from ..errors import InputError
from .atomic import atomic_write

__all__ = ["write_calibration", "npz_bytes", "OUTPUT_FILES"]

OUTPUT_FILES = ("chain.npz", "diagnostics.json", "trace.png", "run.json", "summary.json",
                "summary.md", "corner.png", "predictive.json", "predictive.png")
_EPOCH = (1980, 1, 1, 0, 0, 0)


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """A ``.npz`` archive (readable by ``np.load``) whose bytes depend on the arrays only."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(arrays):
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_EPOCH)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            with zf.open(info, "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.asarray(arrays[name]), allow_pickle=False)
    return buf.getvalue()


def _chain_arrays(outcome) -> dict[str, np.ndarray]:
    """The arrays of chain.npz (see the module docstring) of ``outcome``."""
    from ..calibrate.report import config_doc
    from ..calibrate.run import to_natural
    prob = outcome.problem
    cfg = prob.cal.cfg
    return {"chain": outcome.chain_x, "log_prob": outcome.chain.log_prob,
            "acceptance": outcome.chain.acceptance,
            "start": to_natural(prob, outcome.chain.start_u),
            "parameters": np.array(prob.keys, dtype=str),
            "seed": np.int64(outcome.seed), "burn": np.int64(cfg.n_burn),
            "thin": np.int64(cfg.thin),
            "config_json": np.array(json.dumps(config_doc(outcome), sort_keys=True))}


def write_calibration(outcome, out_dir: str | Path) -> list[Path]:
    """Write the outcome's files under ``out_dir``; returns the paths written."""
    from ..calibrate import plots
    from ..calibrate.report import (config_doc, diagnostics_doc, dumps, predictive_doc,
                                    summary_markdown)
    from ..calibrate.summary import kept_samples
    from .. import __version__
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the output folder: {exc.strerror}", source="--out",
                         value=str(out)) from None
    prob = outcome.problem
    cfg = prob.cal.cfg
    files: dict[str, bytes] = {
        "chain.npz": npz_bytes(_chain_arrays(outcome)),
        "diagnostics.json": dumps(diagnostics_doc(outcome)).encode(),
        "trace.png": plots.trace_png(outcome.chain_x, list(prob.keys), cfg.n_burn),
    }
    if outcome.converged:
        samples = kept_samples(outcome.chain_x, cfg.n_burn, cfg.thin)
        files["summary.json"] = dumps(outcome.summary).encode()
        files["corner.png"] = plots.corner_png(samples, list(prob.keys))
        files["predictive.json"] = dumps(predictive_doc(outcome)).encode()
        figures = ["corner.png", "trace.png"]
        if outcome.predictions:
            x, label = _axis(cfg.predict, len(outcome.predictions))
            files["predictive.png"] = plots.predictive_png(outcome.predictions,
                                                           cfg.predict.quantity, x, label)
            figures.append("predictive.png")
        files["summary.md"] = summary_markdown(outcome, figures).encode()
    run = {"dse_version": __version__, "seed": outcome.seed, "wall_s": outcome.wall_s,
           "converged": outcome.converged, "files": sorted(files) + ["run.json"],
           "config": config_doc(outcome)}
    files["run.json"] = dumps(run).encode()
    written = []
    for name in OUTPUT_FILES:
        path = out / name
        if name in files:
            atomic_write(path, files[name])
            written.append(path)
        elif path.exists():
            path.unlink()    # a stale output of an earlier run
    return written


def _axis(pc, n_rows: int):
    """The numeric x values when the predictions are one numeric axis only, else None."""
    if pc is None or pc.points or len(pc.axes) != 1:
        return None, ""
    (key, values), = pc.axes.items()
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values) \
            and len(values) == n_rows and len(values) > 1:
        return [float(v) for v in values], key
    return None, ""
