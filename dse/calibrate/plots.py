"""Figures of a calibration as PNG bytes: corner plot, walker traces, predictive bands.

Drawn with matplotlib's object API on an Agg canvas (no pyplot, no global
backend switch); nothing here writes a file.
"""

from __future__ import annotations

import io
from typing import Optional, Sequence

import numpy as np

__all__ = ["corner_png", "trace_png", "predictive_png"]

_BAND_90 = "#9ecae1"
_BAND_68 = "#4292c6"
_LINE = "#08306b"


def _figure(width_in: float, height_in: float):
    """A matplotlib Figure of the given size (inches, 100 dpi) on its own Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(width_in, height_in), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _png(fig) -> bytes:
    """The figure as PNG bytes, without metadata that would change between runs."""
    buf = io.BytesIO()
    # No software/version metadata: the same figure gives the same bytes.
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def _levels(hist: np.ndarray, masses=(0.68, 0.95)) -> list[float]:
    """Density levels enclosing the given probability masses of a 2-D histogram."""
    flat = np.sort(hist.ravel())[::-1]
    cum = np.cumsum(flat)
    if cum[-1] <= 0:
        return []
    cum /= cum[-1]
    out = sorted({float(flat[min(np.searchsorted(cum, m), len(flat) - 1)]) for m in masses})
    return [v for v in out if v > 0]


def corner_png(samples: np.ndarray, names: Sequence[str],
               truths: Optional[Sequence[float]] = None, bins: int = 40) -> bytes:
    """The corner plot of ``samples`` (n x ndim, named ``names``) as PNG bytes: marginals
    on the diagonal (median and 90 % interval marked), 68 % and 95 % contours of the
    pairs below it, ``truths`` marked in red when given."""
    n, ndim = samples.shape
    size = max(3.0, 2.2 * ndim)
    fig = _figure(size, size)
    axes = fig.subplots(ndim, ndim, squeeze=False)
    lo = np.quantile(samples, 0.001, axis=0)
    hi = np.quantile(samples, 0.999, axis=0)
    span = np.where(hi > lo, hi - lo, np.abs(lo) * 1e-6 + 1e-12)
    lo, hi = lo - 0.05 * span, hi + 0.05 * span
    for i in range(ndim):
        for j in range(ndim):
            ax = axes[i, j]
            if j > i:
                ax.set_visible(False)
                continue
            if i == j:
                x = samples[:, i]
                ax.hist(x, bins=bins, range=(lo[i], hi[i]), color=_BAND_68, histtype="stepfilled",
                        alpha=0.6)
                q05, q50, q95 = np.quantile(x, [0.05, 0.5, 0.95])
                for q, style in ((q05, ":"), (q50, "-"), (q95, ":")):
                    ax.axvline(q, color=_LINE, ls=style, lw=1)
                ax.set_title(f"{names[i]}\n{q50:.4g} [{q05:.4g}, {q95:.4g}]", fontsize=7)
                ax.set_yticks([])
                ax.set_xlim(lo[i], hi[i])
            else:
                h, xe, ye = np.histogram2d(samples[:, j], samples[:, i], bins=bins,
                                           range=[[lo[j], hi[j]], [lo[i], hi[i]]])
                ax.pcolormesh(xe, ye, h.T, cmap="Blues", shading="flat")
                from scipy.ndimage import gaussian_filter
                smooth = gaussian_filter(h, 1.0)   # contours of a smoothed histogram
                levels = _levels(smooth)
                if len(levels) >= 1 and smooth.max() > min(levels):
                    xc = 0.5 * (xe[1:] + xe[:-1])
                    yc = 0.5 * (ye[1:] + ye[:-1])
                    ax.contour(xc, yc, smooth.T, levels=levels, colors=_LINE, linewidths=0.8)
                ax.set_xlim(lo[j], hi[j])
                ax.set_ylim(lo[i], hi[i])
                if truths is not None:
                    ax.plot(truths[j], truths[i], "x", color="#cb181d")
            if truths is not None:
                ax.axvline(truths[j], color="#cb181d", lw=0.8)
            if i == ndim - 1:
                ax.set_xlabel(names[j], fontsize=7)
            else:
                ax.set_xticklabels([])
            if j == 0 and i > 0:
                ax.set_ylabel(names[i], fontsize=7)
            elif j > 0:
                ax.set_yticklabels([])
            ax.tick_params(labelsize=6)
    fig.tight_layout()
    return _png(fig)


def trace_png(chain: np.ndarray, names: Sequence[str], burn: int) -> bytes:
    """Every walker's value against step, one panel per parameter of ``chain`` (steps,
    walkers, ndim); the first ``burn`` steps shaded.  PNG bytes."""
    steps, walkers, ndim = chain.shape
    fig = _figure(8.0, 1.6 * ndim + 0.6)
    axes = fig.subplots(ndim, 1, squeeze=False, sharex=True)[:, 0]
    x = np.arange(steps)
    for d, ax in enumerate(axes):
        ax.plot(x, chain[:, :, d], color=_LINE, alpha=max(0.05, min(0.5, 8.0 / walkers)),
                lw=0.5)
        ax.axvspan(0, burn, color="#bdbdbd", alpha=0.4, lw=0)
        ax.set_ylabel(names[d], fontsize=7)
        ax.tick_params(labelsize=6)
    axes[-1].set_xlabel("step (burn-in shaded)", fontsize=7)
    fig.tight_layout()
    return _png(fig)


def predictive_png(rows: Sequence[dict], quantity: str,
                   x: Optional[Sequence[float]] = None, x_label: str = "") -> bytes:
    """Median and 68 % / 90 % bands per configuration of ``rows`` (as
    :func:`dse.calibrate.predict.predictive_bands` gives them), against ``x`` (one
    numeric axis, labelled ``x_label``) or side by side; published values as red
    crosses.  PNG bytes."""
    k = len(rows)
    fig = _figure(max(5.0, min(14.0, 0.5 * k + 3)), 4.0)
    ax = fig.subplots()
    pos = np.asarray(x, dtype=float) if x is not None else np.arange(k, dtype=float)
    get = lambda key: np.array([r.get(key, np.nan) for r in rows], dtype=float)  # noqa: E731
    if x is not None:
        ax.fill_between(pos, get("q05"), get("q95"), color=_BAND_90, label="90 %")
        ax.fill_between(pos, get("q16"), get("q84"), color=_BAND_68, label="68 %")
        ax.plot(pos, get("median"), color=_LINE, lw=1.2, label="median")
        ax.set_xlabel(x_label, fontsize=8)
    else:
        med = get("median")
        ax.errorbar(pos, med, yerr=[med - get("q05"), get("q95") - med], fmt="none",
                    ecolor=_BAND_90, elinewidth=6, label="90 %")
        ax.errorbar(pos, med, yerr=[med - get("q16"), get("q84") - med], fmt="none",
                    ecolor=_BAND_68, elinewidth=3, label="68 %")
        ax.plot(pos, med, "o", color=_LINE, ms=3, label="median")
        ax.set_xticks(pos)
        ax.set_xticklabels([r["label"] for r in rows], rotation=30, ha="right", fontsize=6)
    pub = get("published")
    if np.any(np.isfinite(pub)):
        ax.plot(pos, pub, "x", color="#cb181d", ms=7, mew=1.5, label="published")
    ax.set_ylabel(quantity, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=7)
    ax.set_title("posterior predictive (model quantity)", fontsize=9)
    fig.tight_layout()
    return _png(fig)
