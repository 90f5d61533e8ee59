"""Writing a report folder: the Markdown, the HTML page and the figures, atomically.

Each file is written under a temporary name and renamed
(:func:`dse.io.atomic.atomic_write`), so a reader never sees half a file.
Figure files in ``figures/`` that the document does not have (a figure
extension, left by another run into the same folder) are removed, so the
folder always matches the document."""

from __future__ import annotations

from pathlib import Path

from ...errors import InputError
from ...io.atomic import atomic_write
from .blocks import Document
from .html import to_html
from .markdown import FIGURE_DIR, to_markdown

__all__ = ["atomic_write", "write_report"]

_FIGURE_SUFFIXES = (".png", ".svg")


def _prepare(out_dir: Path) -> None:
    """Create ``out_dir/figures``; InputError (source ``--out``) when ``out_dir`` is a
    file or cannot be created."""
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError("exists and is not a folder", source="--out", value=str(out_dir))
    try:
        (out_dir / FIGURE_DIR).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the folder: {exc.strerror}", source="--out",
                         value=str(out_dir)) from None


def write_report(doc: Document, out_dir: Path, markdown_name: str = "report.md",
                 extra: dict[str, bytes | str] | None = None) -> list[Path]:
    """Write ``doc``'s figures to ``out_dir/figures/``, then each of ``extra`` (file name
    -> bytes or text) to ``out_dir``, then the Markdown as ``markdown_name`` and the
    HTML page as ``index.html``.  Returns the paths written, in that order (the page
    last).  InputError when ``out_dir`` cannot be made a folder; ValueError when two
    figures share a name."""
    out_dir = Path(out_dir)
    _prepare(out_dir)
    figs = doc.figures()
    written = []
    for f in figs:
        p = out_dir / FIGURE_DIR / f.name
        atomic_write(p, f.data)
        written.append(p)
    keep = {f.name for f in figs}
    for old in sorted((out_dir / FIGURE_DIR).iterdir()):
        if old.suffix in _FIGURE_SUFFIXES and old.is_file() and old.name not in keep:
            old.unlink()
    for name, data in (extra or {}).items():
        atomic_write(out_dir / name, data)
        written.append(out_dir / name)
    md = out_dir / markdown_name
    atomic_write(md, to_markdown(doc))
    page = out_dir / "index.html"
    atomic_write(page, to_html(doc))
    return written + [md, page]
