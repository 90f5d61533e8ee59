"""A report as a list of blocks, rendered to Markdown and to HTML from the same data.

Both renderings walk the same blocks, so the Markdown file and the HTML page
carry the same text and the same numbers (a test compares them).  Inline
markup inside text is a small subset: ``code`` in backticks and **bold**.

Blocks: :class:`Heading`, :class:`Para`, :class:`Bullets`, :class:`Table`,
:class:`Figure`, :class:`Code`, :class:`Interactive` (a view that exists in the
HTML page only; the Markdown carries its note).  A :class:`Document` is a title plus blocks.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Optional, Sequence, Union

__all__ = ["Heading", "Para", "Bullets", "Table", "Figure", "Code", "Interactive", "Block",
           "Document", "slug", "INLINE"]

#: Inline markup: `code` or **bold** (nothing else is interpreted).
INLINE = re.compile(r"`([^`]+)`|\*\*([^*]+)\*\*")


def slug(text: str) -> str:
    """An HTML id / Markdown anchor for a heading: its text without inline markup, lower
    case, runs of other characters joined by ``-`` (``section`` when nothing is left)."""
    s = re.sub(r"[^0-9a-z]+", "-", INLINE.sub(lambda m: m.group(1) or m.group(2),
                                                 text).lower())
    return s.strip("-") or "section"


@dataclass(frozen=True)
class Heading:
    """A section heading (level 2 or 3; level 1 is the document's title)."""
    level: int
    text: str


@dataclass(frozen=True)
class Para:
    """A paragraph of text with inline markup."""
    text: str


@dataclass(frozen=True)
class Bullets:
    """A bulleted list; each item is text with inline markup."""
    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    """A table of text cells.  ``align`` per column: 'l' or 'r' (numbers right)."""
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    align: Optional[tuple[str, ...]] = None
    caption: str = ""

    def alignment(self) -> tuple[str, ...]:
        """Each column's alignment: ``align`` when given, else "r" for a column whose
        non-empty cells all start with a number, "l" otherwise."""
        if self.align is not None:
            return self.align
        out = []
        for j in range(len(self.header)):
            cells = [r[j] for r in self.rows if j < len(r) and r[j] not in ("", "-", "—")]
            numeric = bool(cells) and all(re.match(r"^[-+−]?[\d.,]+(e[-+]?\d+)?\b", c)
                                          for c in cells)
            out.append("r" if numeric else "l")
        return tuple(out)


@dataclass(frozen=True)
class Figure:
    """An image: ``name`` is its file name under ``figures/``; ``data`` its bytes."""
    name: str
    data: bytes
    caption: str
    alt: str = ""

    @property
    def mime(self) -> str:
        """The figure's MIME type, from its file name (SVG or PNG)."""
        return "image/svg+xml" if self.name.endswith(".svg") else "image/png"


@dataclass(frozen=True)
class Code:
    """Preformatted text (a command, a path list)."""
    text: str


@dataclass(frozen=True)
class Interactive:
    """An interactive view of the HTML page (inline SVG drawn by a small inline script).

    ``kind`` names the view (``front``), ``data_json`` is what it draws (canonical
    JSON), ``note`` the sentence the Markdown shows in its place.
    """
    name: str
    kind: str
    data_json: str
    note: str


Block = Union[Heading, Para, Bullets, Table, Figure, Code, Interactive]


@dataclass
class Document:
    """A titled list of blocks, appended in reading order."""
    title: str
    blocks: list = field(default_factory=list)

    def add(self, *blocks: Block) -> "Document":
        """Append ``blocks`` in order; returns the document (calls chain)."""
        self.blocks.extend(blocks)
        return self

    def h2(self, text: str) -> "Document":
        """Append a level-2 heading (a section); returns the document."""
        return self.add(Heading(2, text))

    def h3(self, text: str) -> "Document":
        """Append a level-3 heading (a subsection); returns the document."""
        return self.add(Heading(3, text))

    def p(self, text: str) -> "Document":
        """Append a paragraph of ``text`` (inline markup allowed); returns the document."""
        return self.add(Para(text))

    def bullets(self, items: Sequence[str]) -> "Document":
        """Append a bulleted list of ``items``; returns the document."""
        return self.add(Bullets(tuple(items)))

    def table(self, header: Sequence[str], rows: Sequence[Sequence[str]],
              align: Optional[Sequence[str]] = None, caption: str = "") -> "Document":
        """Append a :class:`Table` of ``header`` and ``rows`` (cells turned into text),
        ``align`` per column ("l" or "r"; guessed from the cells when None) and a
        ``caption``; returns the document."""
        return self.add(Table(tuple(header), tuple(tuple(str(c) for c in r) for r in rows),
                              tuple(align) if align is not None else None, caption))

    def figure(self, fig: Optional[Figure]) -> "Document":
        """Append ``fig``, or nothing when it is None (a figure function returns None when
        it has no data to draw); returns the document."""
        if fig is not None:
            self.blocks.append(fig)
        return self

    def figures(self) -> list[Figure]:
        """Every figure, in order; ValueError when two share a file name."""
        figs = [b for b in self.blocks if isinstance(b, Figure)]
        names = [f.name for f in figs]
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"figure names used twice: {dup}")
        return figs

    def headings(self) -> list[Heading]:
        """Every heading, in order."""
        return [b for b in self.blocks if isinstance(b, Heading)]
