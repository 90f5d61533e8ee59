"""Reports made from results: ``dse report`` (a sweep or a search) and ``dse reproduce``.

Five rooms, each a package:

* :mod:`.document`: the document model (blocks, their Markdown and HTML
  renderings, a report folder written atomically);
* :mod:`.figures`: every figure family, drawn deterministically with matplotlib
  (imported only when a figure is drawn);
* :mod:`.data`: what reports read from stored results and other inputs;
* :mod:`.exploration`: the report of a sweep or a search (``dse report DIR``);
* :mod:`.reproduce`: the paper's reproduction (``dse reproduce``).

:mod:`.text` formats numbers and one timing result as text (``dse simulate``
prints it).  ``docs/reports.md`` is the user's guide.
"""
