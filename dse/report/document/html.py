"""A :class:`~dse.report.document.Document` as one self-contained HTML page.

Figures are embedded as base64 ``data:`` URIs and the style sheet is inline
(``STYLE``: one column at most 1060 px wide, numeric columns right-aligned in
tabular figures).  A page with an :class:`~dse.report.document.Interactive`
view also carries its data (JSON in a ``<script type="application/json">``,
with ``</`` written ``<\\/`` so it cannot end the script early) and one small
inline script (:mod:`dse.report.document.front_script`) that draws it as SVG:
the page needs no network and no other file, and asks for no favicon."""

from __future__ import annotations

import base64
import html

from .blocks import INLINE, Bullets, Code, Document, Figure, Heading, Interactive, Para, Table, slug

__all__ = ["to_html"]

STYLE = """
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: #1b1f24;
       margin: 0; background: #f6f7f9; line-height: 1.45; font-size: 15px; }
main { max-width: 1060px; margin: 0 auto; padding: 24px 32px 48px; background: #fff;
       box-shadow: 0 0 12px rgba(0,0,0,0.06); }
h1 { font-size: 1.7em; margin: 0.3em 0 0.4em; }
h2 { font-size: 1.3em; margin-top: 1.8em; padding-bottom: 0.2em;
     border-bottom: 2px solid #dfe3e8; }
h3 { font-size: 1.08em; margin-top: 1.4em; }
nav { font-size: 0.92em; background: #f0f3f6; padding: 8px 12px; border-radius: 6px; }
nav a { color: #0b5cad; text-decoration: none; margin-right: 0.9em; white-space: nowrap; }
code { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 0.9em;
       background: #f0f3f6; padding: 0 3px; border-radius: 3px; }
pre { background: #f0f3f6; padding: 8px 12px; overflow-x: auto; border-radius: 6px; }
pre code { background: none; padding: 0; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #d0d7de; padding: 3px 8px; vertical-align: top; }
th { background: #eef1f4; text-align: left; }
td.r, th.r { text-align: right; font-variant-numeric: tabular-nums; }
tr:nth-child(even) td { background: #fafbfc; }
.tablewrap { overflow-x: auto; }
figure { margin: 1.2em 0; text-align: center; }
figure img { max-width: 100%; height: auto; border: 1px solid #e4e7eb; }
figcaption { font-size: 0.9em; color: #444c56; margin-top: 0.3em; text-align: left; }
p.caption { font-size: 0.9em; color: #444c56; margin-top: -0.3em; }
"""


def _inline(text: str) -> str:
    """``text`` HTML-escaped, with `code` and **bold** turned into ``<code>`` and ``<strong>``."""
    out, pos = [], 0
    for m in INLINE.finditer(text):
        out.append(html.escape(text[pos:m.start()], quote=False))
        if m.group(1) is not None:
            out.append(f"<code>{html.escape(m.group(1), quote=False)}</code>")
        else:
            out.append(f"<strong>{html.escape(m.group(2), quote=False)}</strong>")
        pos = m.end()
    out.append(html.escape(text[pos:], quote=False))
    return "".join(out)


def _table(t: Table) -> str:
    """A table as HTML (numeric columns right-aligned), wrapped to scroll, with its caption."""
    al = t.alignment()

    def cls(j: int) -> str:
        """The class attribute of column ``j`` (``r`` when right-aligned)."""
        return ' class="r"' if j < len(al) and al[j] == "r" else ""
    head = "".join(f"<th{cls(j)}>{_inline(h)}</th>" for j, h in enumerate(t.header))
    body = "\n".join("<tr>" + "".join(f"<td{cls(j)}>{_inline(c)}</td>"
                                      for j, c in enumerate(row)) + "</tr>" for row in t.rows)
    out = f'<div class="tablewrap"><table>\n<thead><tr>{head}</tr></thead>\n' \
          f"<tbody>\n{body}\n</tbody></table></div>"
    if t.caption:
        out += f'\n<p class="caption">{_inline(t.caption)}</p>'
    return out


def _figure(f: Figure, number: int) -> str:
    """A figure embedded as a base64 ``data:`` URI, numbered ``number`` in its caption."""
    b64 = base64.b64encode(f.data).decode("ascii")
    alt = html.escape(f.alt or f.caption)
    return (f'<figure id="{html.escape(f.name)}"><img alt="{alt}" '
            f'src="data:{f.mime};base64,{b64}">\n'
            f"<figcaption>Figure {number}. {_inline(f.caption)}</figcaption></figure>")


def to_html(doc: Document, contents: bool = True) -> str:
    """The whole page as UTF-8 text: the title, a contents line (as in the Markdown)
    when there are more than two level-2 headings, every block in order, the
    style sheet inline, and the front's script and style only when the document
    has an :class:`~dse.report.document.Interactive` view.  ``contents=False``
    leaves the contents line out.  TypeError on a block type it does not know."""
    parts = []
    heads = [h for h in doc.headings() if h.level == 2]
    if contents and len(heads) > 2:
        # The same words as the Markdown's contents line.
        links = " · ".join(f'<a href="#{slug(h.text)}">{_inline(h.text)}</a>' for h in heads)
        parts.append(f"<nav>Contents: {links}</nav>")
    number = 0
    for b in doc.blocks:
        if isinstance(b, Heading):
            parts.append(f'<h{b.level} id="{slug(b.text)}">{_inline(b.text)}</h{b.level}>')
        elif isinstance(b, Para):
            parts.append(f"<p>{_inline(b.text)}</p>")
        elif isinstance(b, Bullets):
            parts.append("<ul>\n" + "\n".join(f"<li>{_inline(i)}</li>" for i in b.items)
                         + "\n</ul>")
        elif isinstance(b, Table):
            parts.append(_table(b))
        elif isinstance(b, Figure):
            number += 1
            parts.append(_figure(b, number))
        elif isinstance(b, Code):
            parts.append(f"<pre><code>{html.escape(b.text.rstrip(chr(10)), quote=False)}"
                         "</code></pre>")
        elif isinstance(b, Interactive):
            # "</" cannot end the data early: JSON allows "<\/" for "</".
            data = b.data_json.replace("</", "<\\/")
            parts.append(f'<div class="iv iv-{html.escape(b.kind)}" id="{html.escape(b.name)}">'
                         f'<script type="application/json" class="iv-data">{data}</script>'
                         f'<noscript><p>{_inline(b.note)}</p></noscript></div>')
        else:
            raise TypeError(f"unknown block {type(b).__name__}")
    title = html.escape(doc.title)
    body = "\n".join(parts)
    views = [b for b in doc.blocks if isinstance(b, Interactive)]
    style = STYLE
    if views:
        from .front_script import FRONT_CSS, FRONT_JS
        style += FRONT_CSS
        body += f"\n<script>{FRONT_JS}</script>"
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            # An empty icon: the browser asks for no favicon file.
            "<link rel=\"icon\" href=\"data:,\">\n"
            f"<title>{title}</title>\n<style>{style}</style>\n</head>\n<body>\n<main>\n"
            f"<h1>{_inline(doc.title)}</h1>\n{body}\n</main>\n</body>\n</html>\n")
