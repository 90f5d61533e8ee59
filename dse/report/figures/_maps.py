"""Maps over pairs of axes: a response as a heat map, and which unit limits each cell.

A cell is one pair of levels (:func:`dse.report.data.cells.cell_grid`; a
continuous axis is cut into equal-count bins); its value is the median over
the points in it, which differ in the other axes when there are more than two.
Cells without a done point are grey and hatched, marked ``failed`` when the
points there failed.  The colour scale is logarithmic when the values span a
factor 8, and spans at least 2 % of the largest value, so that differences too
small to matter do not fill the whole colour map."""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from ...machine.timing import UNIT_ORDER
from ..data.cells import Grid, bottleneck_of, cell_grid
from ..data.results import Axis, SweepResults
from ..text import fmt_num
from ._style import UNIT_COLORS, axis_label, figure, finish, unit_label

__all__ = ["heatmap_figure", "bottleneck_figure", "CELL_FONT_PT", "SMALL_CELL_FONT_PT"]

#: Cell labels: the body text's size (9 pt at the report's 110 dpi) up to 8 columns,
#: 8 pt up to 14; rows are tall enough (ROW_IN) for a line of that size with margins.
CELL_FONT_PT = 9.0
SMALL_CELL_FONT_PT = 8.0
ROW_IN = 0.42


def _decorate(ax, grid: Grid, a: Axis, b: Optional[Axis]) -> None:
    """Ticks, labels and no grid or spines for a map of ``grid`` over ``a`` (and ``b``)."""
    ax.set_xticks(range(len(grid.a_labels)))
    rot = 30 if sum(len(s) for s in grid.a_labels) > 36 else 0
    ax.set_xticklabels(grid.a_labels, rotation=rot, ha="right" if rot else "center")
    ax.set_xlabel(axis_label(a.key))
    ax.set_yticks(range(len(grid.b_labels)))
    ax.set_yticklabels(grid.b_labels)
    if b is not None:
        ax.set_ylabel(axis_label(b.key))
    ax.grid(False)
    for spine in ax.spines.values():
        spine.set_visible(False)


def _missing(ax, grid: Grid, annotate: bool) -> None:
    """Hatch the cells of ``grid`` without a done point; with ``annotate``, write
    ``failed`` in those whose points all failed."""
    for i in range(len(grid.a_labels)):
        for j in range(len(grid.b_labels)):
            if (i, j) not in grid.cells:
                ax.add_patch(_hatched(i, j))
                if annotate and (i, j) in grid.failed:
                    ax.text(i, j, "failed", ha="center", va="center", fontsize=SMALL_CELL_FONT_PT,
                            color="#b00020")


def _plain_ticks(axis) -> None:
    """Colour-bar ticks as plain numbers (no offset, no 10^k notation)."""
    from matplotlib.ticker import FuncFormatter, NullFormatter
    axis.set_major_formatter(FuncFormatter(lambda v, _pos: fmt_num(float(v), 4)))
    axis.set_minor_formatter(NullFormatter())


def _hatched(i: int, j: int):
    """The grey hatched square of cell (i, j)."""
    from matplotlib.patches import Rectangle
    return Rectangle((i - 0.5, j - 0.5), 1, 1, facecolor="#eeeeee", edgecolor="#bbbbbb",
                     hatch="xx", linewidth=0.0)


def heatmap_figure(results: SweepResults, pairs: Sequence[tuple[Axis, Axis]], metric: str,
                   name: str, caption: str, fmt: str = "png"):
    """One heat map per pair of ``pairs``: the median of ``metric`` (frame time in ms)
    over each cell's done points (:func:`~dse.report.data.cells.cell_grid`), on a log
    colour scale when the values span a factor 8, the value written in each cell of a
    map of at most 14 x 14.  A pair is ``(a, b)`` over ``results``, or ``(a, b,
    points, title)`` with its own points and panel title.  Returns the Figure
    ``name.fmt``, or None without pairs."""
    if not pairs:
        return None
    from matplotlib.colors import LogNorm, Normalize
    scale = 1e3 if metric == "frame_time_s" else 1.0
    unit = "frame time (ms)" if metric == "frame_time_s" else axis_label(metric)
    # A pair may carry its own points and title: (a, b, results, title), one panel each.
    grids = [(p[0], p[1], cell_grid(p[2] if len(p) > 2 else results, p[0], p[1]),
              p[3] if len(p) > 3 else None) for p in pairs]
    cols = 1 if len(grids) == 1 else 2
    nrows = -(-len(grids) // cols)
    width = 7.0 if cols == 1 else 11.0
    heights = [max(2.6, ROW_IN * len(g.b_labels) + 1.6) for _, _, g, _ in grids]
    with figure(width, sum(heights[::cols]) + 0.4) as fig:
        axs = fig.subplots(nrows, cols, squeeze=False)
        for k, (a, b, g, title) in enumerate(grids):
            ax = axs[k // cols][k % cols]
            m = np.full((len(g.b_labels), len(g.a_labels)), np.nan)
            for (i, j), rows in g.cells.items():
                vals = sorted(float(r[metric]) * scale for r in rows
                              if isinstance(r.get(metric), (int, float)))
                if vals:
                    m[j, i] = vals[len(vals) // 2]
            finite = m[np.isfinite(m)]
            if finite.size == 0:
                ax.set_visible(False)
                continue
            lo, hi = float(finite.min()), float(finite.max())
            if hi - lo < 0.02 * abs(hi):
                # Differences under 2 % would otherwise span the whole colour map.
                lo = hi - 0.02 * abs(hi) if hi else -1.0
            norm = LogNorm(lo, hi) if lo > 0 and hi / lo >= 8 else Normalize(lo, hi or 1)
            im = ax.imshow(np.ma.masked_invalid(m), origin="lower", aspect="auto",
                           cmap="viridis", norm=norm)
            small = len(g.a_labels) <= 14 and len(g.b_labels) <= 14
            _missing(ax, g, small)
            if small:
                for (j, i), v in np.ndenumerate(m):
                    if np.isfinite(v):
                        bright = norm(v) > 0.6
                        ax.text(i, j, fmt_num(float(v), 3), ha="center", va="center",
                                fontsize=CELL_FONT_PT if len(g.a_labels) <= 8
                                else SMALL_CELL_FONT_PT,
                                color="black" if bright else "white")
            _decorate(ax, g, a, b)
            cb = fig.colorbar(im, ax=ax, fraction=0.05, pad=0.02)
            cb.set_label(unit)
            if isinstance(norm, LogNorm):
                from matplotlib.ticker import LogLocator
                cb.ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            _plain_ticks(cb.ax.yaxis)
            others = len(results.axes) > 2
            ax.set_title(title or (f"{unit.split(' (')[0]}"
                                   + (" (median over the other axes)" if others else "")),
                         loc="left", fontsize=CELL_FONT_PT if title else None)
        for k in range(len(grids), nrows * cols):
            axs[k // cols][k % cols].set_visible(False)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt=f"heat maps of {unit}")


def bottleneck_figure(results: SweepResults, a: Axis, b: Optional[Axis], name: str,
                      caption: str, fmt: str = "png"):
    """The unit that limits most of each cell's points over axes ``a`` and ``b`` (a
    single row when ``b`` is None), coloured by unit, with its share written where it
    is under 100 % (maps of at most 16 x 16).  Returns the Figure ``name.fmt``."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    g = cell_grid(results, a, b)
    codes = {u: k for k, u in enumerate(UNIT_ORDER + ("none",))}
    m = np.full((len(g.b_labels), len(g.a_labels)), np.nan)
    text = {}
    for (i, j), rows in g.cells.items():
        u, share = bottleneck_of(rows)
        m[j, i] = codes[u]
        text[(i, j)] = unit_label(u) + ("" if share >= 0.999 else f"\n{share:.0%}")
    cmap = ListedColormap([UNIT_COLORS[u] for u in codes])
    h = max(1.8, ROW_IN * len(g.b_labels) + 1.5)
    with figure(7.5, h + 0.5) as fig:
        ax = fig.subplots()
        ax.imshow(np.ma.masked_invalid(m), origin="lower", aspect="auto", cmap=cmap,
                  vmin=-0.5, vmax=len(codes) - 0.5)
        small = len(g.a_labels) <= 16 and len(g.b_labels) <= 16
        _missing(ax, g, small)
        if small:
            for (i, j), t in text.items():
                ax.text(i, j, t, ha="center", va="center", fontsize=SMALL_CELL_FONT_PT,
                        color="white",
                        fontweight="bold")
        _decorate(ax, g, a, b)
        if b is None:
            ax.set_yticks([])
        present = [u for u in codes if any(r.get("bottleneck") == u for rows in g.cells.values()
                                           for r in rows)]
        ax.legend(handles=[Patch(facecolor=UNIT_COLORS[u], label=unit_label(u))
                           for u in present],
                  loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False,
                  title="limited by")
        others = len(results.axes) > (2 if b is not None else 1)
        ax.set_title("bottleneck" + (" (most points of the cell; share when not all)"
                                     if others else ""), loc="left")
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="bottleneck map")
