"""The report figures: one private module per family, their public functions here.

Every figure is drawn with matplotlib's object API on its own canvas inside
the report's fixed style (:mod:`._style`), and returned as a
:class:`~dse.report.document.Figure` block holding PNG or SVG bytes; the
same data give the same bytes.  matplotlib is imported inside the drawing
functions only, so importing this package (or ``dse``) does not load it.

Families:

* style and plumbing (``_style``): :func:`figure`, :func:`finish`, labels,
  log scales, the 25 ms / 30 / 60 frames/s reference lines, PNG palettes;
* a response against each swept axis (``_response``): :func:`response_figure`;
* maps over pairs of axes (``_maps``): :func:`heatmap_figure`,
  :func:`bottleneck_figure`;
* the pipeline Gantt chart (``_gantt``): :func:`gantt_figure`;
* utilisation per unit (``_units``): :func:`utilisation_figure`;
* cost against speed (``_cost``): :func:`cost_figure`;
* the sensitivity ranking (``_sensitivity``): :func:`sensitivity_figure`;
* the benchmark and calibration inputs (``_inputs``): :func:`bench_figure`,
  :func:`bands_figure`;
* a search's hypervolume history (``_search``): :func:`history_figure`.

Figures only the paper's reproduction draws live with it
(:mod:`dse.report.reproduce.figures`).
"""

from ._cost import cost_figure
from ._gantt import gantt_figure
from ._inputs import bands_figure, bench_figure
from ._maps import bottleneck_figure, heatmap_figure
from ._response import response_figure
from ._search import history_figure
from ._sensitivity import sensitivity_figure
from ._style import (FORMATS, REFERENCE_LINES_MS, UNIT_COLORS, axis_label, figure, finish,
                     numeric_xaxis, palette_png, reference_lines, set_scale, unit_label)
from ._units import utilisation_figure

__all__ = ["figure", "finish", "FORMATS", "UNIT_COLORS", "REFERENCE_LINES_MS",
           "axis_label", "unit_label", "reference_lines", "set_scale", "numeric_xaxis",
           "palette_png", "response_figure", "heatmap_figure", "bottleneck_figure",
           "gantt_figure", "utilisation_figure", "cost_figure", "sensitivity_figure",
           "bench_figure", "bands_figure", "history_figure"]
