"""A :class:`~dse.report.document.Document` as GitHub-flavoured Markdown.

Figures are links to ``figures/NAME`` (:data:`FIGURE_DIR`), numbered in
order with their captions; an :class:`~dse.report.document.Interactive`
view, which only the HTML page can show, is replaced by its note.  A
document with more than two level-2 headings opens with a contents line."""

from __future__ import annotations

from .blocks import Bullets, Code, Document, Figure, Heading, Interactive, Para, Table, slug

__all__ = ["to_markdown", "FIGURE_DIR"]

#: Folder, beside the Markdown file, that holds the figures.
FIGURE_DIR = "figures"


def _cell(text: str) -> str:
    """A table cell's text with ``|`` escaped and line breaks as spaces."""
    return text.replace("|", "\\|").replace("\n", " ")


def _table(t: Table) -> list[str]:
    """The lines of a pipe table (right-aligned columns marked ``---:``), then its caption."""
    al = t.alignment()
    lines = ["| " + " | ".join(_cell(h) for h in t.header) + " |",
             "|" + "|".join("---:" if a == "r" else "---" for a in al) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in t.rows]
    if t.caption:
        lines += ["", t.caption]
    return lines


def to_markdown(doc: Document, contents: bool = True) -> str:
    """The document as Markdown text (ending in one newline); figures are
    ``figures/NAME`` links.  ``contents=False`` leaves the contents line out.
    TypeError on a block type it does not know."""
    out = [f"# {doc.title}", ""]
    heads = [h for h in doc.headings() if h.level == 2]
    if contents and len(heads) > 2:
        out += ["Contents: " + " · ".join(f"[{h.text}](#{slug(h.text)})" for h in heads), ""]
    number = 0
    for b in doc.blocks:
        if isinstance(b, Heading):
            out += ["#" * b.level + " " + b.text, ""]
        elif isinstance(b, Para):
            out += [b.text, ""]
        elif isinstance(b, Bullets):
            out += [f"- {item}" for item in b.items] + [""]
        elif isinstance(b, Table):
            out += _table(b) + [""]
        elif isinstance(b, Figure):
            number += 1
            out += [f"![{b.alt or b.caption}]({FIGURE_DIR}/{b.name})", "",
                    f"Figure {number}. {b.caption}", ""]
        elif isinstance(b, Code):
            out += ["```", b.text.rstrip("\n"), "```", ""]
        elif isinstance(b, Interactive):
            out += [b.note, ""]
        else:   # a new block type must be rendered here and in html.py
            raise TypeError(f"unknown block {type(b).__name__}")
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n"
