"""Markdown written by another part of the project (the image study), as report blocks.

Only the subset the project writes is understood: ATX headings, paragraphs,
``-``/``*`` bullet lists (continuation lines indented), pipe tables (a
right-aligned rule ``---:`` gives a right-aligned column) and fenced code.
Headings are moved down under the section that embeds them (``#`` becomes
``###`` by default).  An image line (``![alt](path)``) cannot be embedded from
here and becomes a note naming the file."""

from __future__ import annotations

import re

from .blocks import Block, Bullets, Code, Heading, Para, Table

__all__ = ["blocks_from_markdown"]

_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_IMAGE = re.compile(r"^!\[([^\]]*)\]\(([^)]*)\)\s*$")
_BULLET = re.compile(r"^\s*[-*]\s+(.*)$")
_RULE = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")


def _cells(line: str) -> list[str]:
    """The cells of a pipe-table row, ``\\|`` unescaped."""
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|") and not s.endswith("\\|"):
        s = s[:-1]
    parts = re.split(r"(?<!\\)\|", s)
    return [p.strip().replace("\\|", "|") for p in parts]


def blocks_from_markdown(text: str, top_level: int = 3) -> list[Block]:
    """The blocks of Markdown ``text`` (the subset of the module docstring); its
    smallest heading level becomes ``top_level`` and the others keep their depth
    below it (levels kept between 2 and 4).  Returns the list of blocks."""
    lines = text.splitlines()
    levels = [len(m.group(1)) for m in map(_HEADING.match, lines) if m]
    shift = top_level - min(levels) if levels else 0
    out: list[Block] = []
    para: list[str] = []

    def flush() -> None:
        """Close the paragraph being read, if any."""
        if para:
            out.append(Para(" ".join(s.strip() for s in para)))
            para.clear()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.strip().startswith("```"):
            flush()
            body = []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                body.append(lines[i])
                i += 1
            out.append(Code("\n".join(body)))
        elif (m := _HEADING.match(line)):
            flush()
            out.append(Heading(min(4, max(2, len(m.group(1)) + shift)), m.group(2)))
        elif (m := _IMAGE.match(line.strip())):
            flush()
            out.append(Para(f"(Figure `{m.group(2)}` of the study: {m.group(1)}; not "
                            "embedded here.)"))
        elif line.strip().startswith("|") and i + 1 < len(lines) and _RULE.match(lines[i + 1]):
            flush()
            header = _cells(line)
            rule = _cells(lines[i + 1])
            align = tuple("r" if c.endswith(":") and not c.startswith(":") else "l"
                          for c in rule)
            rows = []
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                cells = _cells(lines[i])
                rows.append(tuple((cells + [""] * len(header))[:len(header)]))
                i += 1
            out.append(Table(tuple(header), tuple(rows),
                             align if len(align) == len(header) else None))
            continue
        elif (m := _BULLET.match(line)):
            flush()
            items = [m.group(1)]
            i += 1
            while i < len(lines) and (_BULLET.match(lines[i]) or
                                      (lines[i].startswith("  ") and lines[i].strip())):
                b = _BULLET.match(lines[i])
                if b:
                    items.append(b.group(1))
                else:
                    items[-1] += " " + lines[i].strip()
                i += 1
            out.append(Bullets(tuple(items)))
            continue
        elif not line.strip():
            flush()
        else:
            para.append(line)
        i += 1
    flush()
    return out
