"""The report of one sweep or search as a Document (no I/O: the caller reads and writes).

    results (+ a traced point, benchmark, calibration, search) -> Document -> Markdown, HTML

Sections, in order: the question; the search's fronts (a search); per workload, frame
time, what limits each point, cost against speed, sensitivity and image quality; the
interactive front; benchmark and calibration when given; failed points; every point."""

from __future__ import annotations

from typing import Optional

from ..data.results import Axis, SweepResults
from ..data.sensitivity import sensitivities
from ..data.workloads import split_workloads
from ..document import Document
from .appendix import bench_section, calibration_section, failed_section, points_section
from .design import cost_section, images_section, sensitivity_section
from .frame_time import frame_time_section
from .front import front_section
from .limits import limits_section
from .question import question_section, workloads_section
from .search import search_section
from .shared import ReportInputs

__all__ = ["ReportInputs", "sweep_document"]


class _Scoped:
    """A Document seen by one workload's sections: their headings become level 3 and
    name the workload, their figure files carry its number (``-w2``) and PNGs are
    stored with a palette (the page holds every workload's figures).  Everything else
    is the document's own."""

    def __init__(self, doc: Document, label: str, number: int) -> None:
        """Scope ``doc`` to the workload ``label``, figure suffix ``-w{number}``."""
        self.doc, self.label, self.number = doc, label, number

    def h2(self, text: str):
        """A section or subsection heading of the workload's: level 3, with the
        workload's name."""
        return self.doc.h3(f"{text} — {self.label}")

    h3 = h2

    def figure(self, fig):
        """Add ``fig`` (when not None) renamed for the workload, a PNG with a palette."""
        if fig is None:
            return self.doc
        import dataclasses
        stem, dot, ext = fig.name.rpartition(".")
        data = fig.data
        if fig.mime == "image/png":
            from ..figures import palette_png
            data = palette_png(data)
        return self.doc.figure(dataclasses.replace(fig, name=f"{stem}-w{self.number}{dot}{ext}",
                                                   data=data))

    def __getattr__(self, name):
        """Every other method is the document's."""
        return getattr(self.doc, name)


def _ranked_axes(res: SweepResults, sens) -> list[Axis]:
    """The sweep's axes, most influential first (the order of ``sens``), the rest by key."""
    order = {s.key: k for k, s in enumerate(sens)}
    return sorted(res.axes, key=lambda a: (order.get(a.key, len(order)), a.key))


def _design_sections(doc, res: SweepResults, inp: ReportInputs, timeline: bool) -> None:
    """The sections of one workload (or of a sweep with one): frame time, what limits
    each point (with the pipeline timeline when ``timeline``), cost against speed,
    sensitivity and image quality."""
    sens = sensitivities(res.axes, res.done)
    axes = _ranked_axes(res, sens)
    frame_time_section(doc, res, axes, inp)
    limits_section(doc, res, axes, inp, timeline=timeline)
    cost_section(doc, res, inp)
    sensitivity_section(doc, res, sens, inp)
    images_section(doc, res, axes, inp)


def sweep_document(res: SweepResults, inp: Optional[ReportInputs] = None) -> Document:
    """The whole report of a sweep, or of a search when ``inp.search`` is set, as a
    :class:`~dse.report.document.Document` (sections in the module docstring's
    order).  ``inp`` defaults to no timeline, benchmark or calibration and PNG
    figures."""
    inp = inp or ReportInputs()
    doc = Document(f"{'Search' if inp.search is not None else 'Sweep'} report: {res.name}")
    question_section(doc, res)
    if inp.search is not None:
        search_section(doc, inp.search, {r["config_hash"]: r for r in res.rows}, inp.fmt)
    workloads, follows = split_workloads(res)
    if len(workloads) <= 1:
        _design_sections(doc, res, inp, True)
    else:
        workloads_section(doc, res, workloads, follows)
        traced = inp.replay.row["point_index"] if inp.replay is not None else None
        for w in workloads:
            doc.h2(f"Workload: {w.label}")
            here = traced is not None and any(r["point_index"] == traced
                                              for r in w.results.rows)
            _design_sections(_Scoped(doc, w.label, w.index + 1), w.results, inp,
                             here or (traced is None and w.index == 0))
    front_section(doc, workloads if len(workloads) > 1 else None, res)
    bench_section(doc, inp)
    calibration_section(doc, inp)
    failed_section(doc, res)
    points_section(doc, res)
    return doc
