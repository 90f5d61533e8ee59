"""Smaller PNG figures for reports with several workloads (each section is drawn per
workload, so a page holds several times the figures of a one-workload report).

A figure is re-encoded with an adaptive 256-colour palette (median cut, no dithering):
the report's figures are flat colours, lines and text, which a palette keeps exactly
enough to read, at about a third of the bytes.  Deterministic: the same PNG gives the
same bytes.
"""

from __future__ import annotations

import io

__all__ = ["palette_png"]


def palette_png(data: bytes) -> bytes:
    """``data`` (a PNG) with a 256-colour palette, or unchanged if that is not smaller."""
    from PIL import Image
    with Image.open(io.BytesIO(data)) as im:
        q = im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT,
                                       dither=Image.Dither.NONE)
    out = io.BytesIO()
    q.save(out, format="PNG", optimize=True)
    small = out.getvalue()
    return small if len(small) < len(data) else data
