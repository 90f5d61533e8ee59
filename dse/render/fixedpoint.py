"""Fixed-point words of the LUT outputs and the VCP datapath.

A b-bit unsigned word holds a value in [0, 1] as k / (2^b - 1), k = 0 ... 2^b - 1, so
that 0 (no colour) and 1 (fully transparent) are exact: an empty sample stays an
exact identity of the compositing operator at every word length.  Every result is
rounded to the nearest word (ties upward, as an adder with a half-LSB carry-in
does) and saturates at 0 and 1.  ``None`` bits means float64 (no rounding).
"""

from __future__ import annotations

import numpy as np

__all__ = ["word_scale", "quantize"]


def word_scale(bits: int | None) -> float:
    """The scale 2^b - 1 of a b-bit word, or 0.0 for float64 (the compiled loops' "no rounding")."""
    return 0.0 if bits is None else float((1 << int(bits)) - 1)


def quantize(x, bits: int | None):
    """``x`` rounded to the nearest b-bit word value (saturating to [0, 1]); float64 if None."""
    x = np.asarray(x, dtype=np.float64)
    if bits is None:
        return x
    s = word_scale(bits)
    return np.clip(np.floor(x * s + 0.5) / s, 0.0, 1.0)
