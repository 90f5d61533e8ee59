"""Figure plumbing shared by every report figure: style, colours, labels, bytes out.

Figures are drawn with matplotlib's object API on their own canvas (no
pyplot, no global backend) inside a fixed ``rc_context`` (:data:`RC`), so the
same data give the same bytes: one bundled font (DejaVu Sans) at fixed sizes,
a fixed SVG hash salt, and no date or software version in the file's
metadata.  matplotlib is imported inside the functions only.

Frame-time axes carry the reference lines of :data:`REFERENCE_LINES_MS`: the
paper's 25 ms (:data:`dse.report.reproduce.paper.PAPER_FRAME_S`) and 30 and
60 frames per second."""

from __future__ import annotations

import io
import math
import re
from contextlib import contextmanager
from typing import Iterable, Optional, Sequence

from ..document.blocks import Figure
from ..reproduce.paper import PAPER_FRAME_S
from ..text import fmt_num

__all__ = ["UNIT_COLORS", "REFERENCE_LINES_MS", "figure", "finish",
           "axis_label", "unit_label", "reference_lines", "set_scale", "numeric_xaxis",
           "FORMATS", "palette_png"]

#: Figure formats a report can write.
FORMATS = ("png", "svg")
#: Resolution of PNG figures (dots per inch).
DPI = 110
#: The report's matplotlib style, in force while a figure is drawn and saved.
RC = {
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 8.0,
    "figure.titlesize": 11.0,
    "axes.grid": True,
    "grid.color": "#dddddd",
    "grid.linewidth": 0.6,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "svg.hashsalt": "dse-report",
    "svg.fonttype": "path",
    "path.simplify": True,
    "image.interpolation": "nearest",
}
#: One colour per unit of the pipeline (Okabe-Ito, colour-blind safe), and grey for none.
UNIT_COLORS = {"rdp": "#E69F00", "pvm": "#0072B2", "lut": "#009E73", "vcp": "#D55E00",
               "sp": "#CC79A7", "none": "#999999"}
_PAPER_MS = PAPER_FRAME_S * 1e3
#: Reference frame times (ms, label, colour, line style): the paper's 25 ms, and 30 and 60
#: frames per second.
REFERENCE_LINES_MS = ((_PAPER_MS, f"paper: {_PAPER_MS:g} ms", "#b00020", "-"),
                      (1e3 / 30, "30 frames/s", "#555555", "--"),
                      (1e3 / 60, "60 frames/s", "#555555", ":"))

_UNITS = (("_mb_per_s", "MB/s"), ("_ns", "ns"), ("_ps", "ps"), ("_us", "us"), ("_ms", "ms"),
          ("_s", "s"), ("_bits", "bits"), ("_db", "dB"), ("_deg", "degrees"),
          ("_bytes", "bytes"))
_NAMES = {"volume.n": "n (voxels per edge)", "vmu.nodes": "VMU nodes", "scene": "scene",
          "frame_time_s": "frame time", "psnr_db": "PSNR (dB)",
          "vcp.arity": "VCP tree arity", "rdp.culling": "ray culling",
          "vmu.interpolation": "interpolation", "lut.delta_d_levels": "Δd levels",
          "screen.width": "screen width (pixels)", "screen.height": "screen height (pixels)"}


def axis_label(key: str) -> str:
    """A readable label with its unit for a config key or a result column:
    ``memory.cycle_ns`` -> ``memory cycle (ns)``, ``vcp.node_latency_ns`` -> ``VCP node
    latency (ns)``; a few keys have names of their own (``volume.n`` -> ``n (voxels per
    edge)``).  Returns the label."""
    if key in _NAMES:
        return _NAMES[key]
    name, unit = key, ""
    for suffix, u in _UNITS:
        if key.endswith(suffix):
            name, unit = key[: -len(suffix)], u
            break
    words = re.sub(r"[._]+", " ", name).strip()
    for short in ("rdp", "pvm", "lut", "vcp", "sp", "vmu", "fifo", "rms"):
        words = re.sub(rf"\b{short}\b", short.upper(), words)
    return f"{words} ({unit})" if unit else words


def unit_label(unit: str) -> str:
    """A unit's name as the figures write it: ``pvm`` -> ``PVM``; anything that is not a
    unit (``none``, ``?``) unchanged."""
    return unit.upper() if unit in UNIT_COLORS else unit


@contextmanager
def figure(width_in: float, height_in: float):
    """A context manager yielding a new matplotlib Figure of ``width_in`` x ``height_in``
    inches at the report's resolution, with the report's style (:data:`RC`) in force
    while it is drawn."""
    import matplotlib
    from matplotlib.figure import Figure as MplFigure
    with matplotlib.rc_context(RC):
        fig = MplFigure(figsize=(width_in, height_in), dpi=DPI)
        yield fig


def finish(fig, name: str, caption: str, fmt: str = "png", alt: str = "") -> Figure:
    """Render ``fig`` to ``fmt`` bytes ("png" at the report's resolution, or "svg";
    no date or software name written) and return them as a
    :class:`~dse.report.document.Figure` block named ``NAME.FMT`` with ``caption``
    and ``alt`` text (the caption when empty)."""
    import matplotlib
    buf = io.BytesIO()
    with matplotlib.rc_context(RC):
        if fmt == "svg":
            from matplotlib.backends.backend_svg import FigureCanvasSVG
            FigureCanvasSVG(fig)
            fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            FigureCanvasAgg(fig)
            fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return Figure(name=f"{name}.{fmt}", data=buf.getvalue(), caption=caption, alt=alt)


def numeric_xaxis(ax, axis) -> None:
    """Set up the x axis of ``ax`` for a numeric sweep axis ``axis``: linear or log
    (:func:`set_scale` on its values), and the axis' own values and labels as the ticks
    when it has at most 12 discrete ones."""
    set_scale(ax, "x", [float(v) for v in axis.values])
    if not axis.continuous and len(axis.values) <= 12:
        ax.set_xticks([float(v) for v in axis.values])
        ax.set_xticklabels(axis.labels)
        ax.minorticks_off()


def set_scale(ax, axis: str, values: Iterable[float]) -> str:
    """Give ``ax``'s ``axis`` ("x" or "y") a log scale, with plain-number ticks at 1, 2
    and 5 x 10^k, when every finite value is positive and they span a factor of 8 or
    more; leave it linear otherwise.  Returns "log" or "linear"."""
    vals = [v for v in values if v is not None and math.isfinite(v)]
    if vals and min(vals) > 0 and max(vals) / min(vals) >= 8:
        from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
        (ax.set_xscale if axis == "x" else ax.set_yscale)("log")
        target = ax.xaxis if axis == "x" else ax.yaxis
        # Plain numbers at 1, 2, 5 x 10^k rather than 4 x 10^2 labels.
        subs = (1.0, 2.0, 5.0) if max(vals) / min(vals) < 1e4 else (1.0,)
        target.set_major_locator(LogLocator(base=10, subs=subs))
        target.set_major_formatter(FuncFormatter(lambda v, _pos: fmt_num(float(v), 3)))
        target.set_minor_formatter(NullFormatter())
        return "log"
    return "linear"


def reference_lines(ax, values_ms: Sequence[float], legend: bool = True,
                    horizontal: bool = True) -> Optional[str]:
    """Draw the 25 ms, 30 and 60 frames/s lines (:data:`REFERENCE_LINES_MS`) on a
    frame-time axis of ``ax`` in ms: horizontal lines, or vertical ones with
    ``horizontal=False``; labelled for the legend unless ``legend`` is False.

    When the data (``values_ms``) lie more than a factor 20 away from the lines,
    drawing them would squash the data into a sliver: they are left out and a
    note in the axes says where they are.  Returns that note, or None when the
    lines were drawn (or there is no finite positive value)."""
    vals = [v for v in values_ms if v is not None and math.isfinite(v) and v > 0]
    if not vals:
        return None
    lo, hi = min(vals), max(vals)
    if hi < 1e3 / 60 / 20 or lo > _PAPER_MS * 20:
        where = "above" if hi < 1e3 / 60 / 20 else "below"
        note = (f"25 ms, 30 and 60 frames/s lie far {where} the data "
                f"({fmt_num(lo, 3)} to {fmt_num(hi, 3)} ms): not drawn")
        ax.text(0.99, 0.98 if where == "above" else 0.02, note, transform=ax.transAxes,
                ha="right", va="top" if where == "above" else "bottom", fontsize=7,
                color="#555555")
        return note
    line = ax.axhline if horizontal else ax.axvline
    for ms, label, color, style in REFERENCE_LINES_MS:
        line(ms, color=color, linestyle=style, linewidth=1.0, label=label if legend else None,
             zorder=1)
    return None


def palette_png(data: bytes) -> bytes:
    """``data`` (PNG bytes) re-encoded with an adaptive 256-colour palette (median cut,
    no dithering), or ``data`` unchanged when that is not smaller.

    The report's figures are flat colours, lines and text, which a palette keeps
    exactly enough to read at about a third of the bytes; a report with several
    workloads holds several times the figures, so it stores them this way.  The
    same PNG gives the same bytes."""
    from PIL import Image
    with Image.open(io.BytesIO(data)) as im:
        q = im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT,
                                       dither=Image.Dither.NONE)
    out = io.BytesIO()
    q.save(out, format="PNG", optimize=True)
    small = out.getvalue()
    return small if len(small) < len(data) else data
