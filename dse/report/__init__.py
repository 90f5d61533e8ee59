"""Reports made from results: ``dse report`` (a sweep) and ``dse reproduce`` (the paper).

A report is a :class:`~dse.report.doc.Document` (blocks of text, tables and
figures) rendered twice from the same blocks: Markdown (``markdown.py``) and
one self-contained HTML page (``html.py``).  Figures are matplotlib PNG or
SVG bytes drawn deterministically (``figures.py``).  ``build.report_sweep``
is the ``dse report`` pipeline; ``docs/reports.md`` is the user's guide.
"""
