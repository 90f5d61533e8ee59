"""The document model: a report as blocks, written as Markdown and as one HTML page.

* :mod:`.blocks`: the blocks (:class:`Heading`, :class:`Para`, :class:`Bullets`,
  :class:`Table`, :class:`Figure`, :class:`Code`, :class:`Interactive`) and
  :class:`Document`, a title plus blocks in reading order;
* :mod:`.markdown` and :mod:`.html`: the two renderings of the same blocks
  (:func:`to_markdown`, :func:`to_html`), so both carry the same text and
  numbers;
* :mod:`.front_script`: the inline script and style the HTML page carries for
  an :class:`Interactive` view (no network, no library);
* :mod:`.from_markdown`: Markdown another part of the project wrote, read back
  into blocks (:func:`blocks_from_markdown`);
* :mod:`.write`: a report folder written atomically (:func:`write_report`).

Nothing here knows what a sweep or the paper is.
"""

from .blocks import Block, Bullets, Code, Document, Figure, Heading, Interactive, Para, Table, slug
from .from_markdown import blocks_from_markdown
from .html import to_html
from .markdown import FIGURE_DIR, to_markdown
from .write import write_report

__all__ = ["Block", "Bullets", "Code", "Document", "Figure", "Heading", "Interactive", "Para",
           "Table", "slug", "blocks_from_markdown", "to_html", "to_markdown", "FIGURE_DIR",
           "write_report"]
