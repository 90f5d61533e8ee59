"""The document model: one list of blocks rendered as Markdown and as HTML, and Markdown
read back into blocks."""

from __future__ import annotations

from dse.report.document import Document, blocks_from_markdown, to_html, to_markdown


def test_markdown_and_html_render_the_same_blocks():
    doc = Document("T <1>")
    doc.h2("Part **one**")
    doc.p("a < b & `c|d` **e**")
    doc.table(("k", "v"), [("x|y", "1,024"), ("z", "2.5")])
    doc.bullets(["one", "two `2`"])
    md = to_markdown(doc)
    page = to_html(doc)
    assert "| x\\|y | 1,024 |" in md and "|---|---:|" in md
    assert "<p>a &lt; b &amp; <code>c|d</code> <strong>e</strong></p>" in page
    assert '<td class="r">1,024</td>' in page and "<li>two <code>2</code></li>" in page
    assert "<title>T &lt;1&gt;</title>" in page and '<h2 id="part-one">' in page


def test_study_markdown_becomes_blocks():
    text = ("Intro line\ncontinues.\n\n**Table**\n\n| a | b |\n|---|---:|\n| 1 | 2 |\n\n"
            "# Big\n\n- x\n- y\n\n![pic](p.png)\n")
    blocks = blocks_from_markdown(text, top_level=4)
    kinds = [type(b).__name__ for b in blocks]
    assert kinds == ["Para", "Para", "Table", "Heading", "Bullets", "Para"]
    assert blocks[0].text == "Intro line continues."
    assert blocks[2].rows == (("1", "2"),) and blocks[2].align == ("l", "r")
    assert blocks[3].level == 4 and "not embedded" in blocks[5].text
