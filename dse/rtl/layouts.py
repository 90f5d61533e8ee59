"""The payloads of the streams between the units (Amaranth data layouts)."""

from __future__ import annotations

from amaranth import signed, unsigned
from amaranth.lib import data

__all__ = ["ray_layout", "samples_layout", "leaves_layout", "leaf_layout", "pixel_layout"]


def _pixel_bits(p) -> int:
    """Bits of a pixel number on the screen of ``p`` (``params.RtlParams``)."""
    return max(1, (p.width * p.height - 1).bit_length())


def _level_bits(p) -> int:
    """Bits of a Delta-d table number."""
    return max(1, (p.delta_levels - 1).bit_length())


def ray_layout(p) -> data.StructLayout:
    """What the RDP sends: pixel, principal axis and sign, o_a, entry and step (fixed point),
    Delta-d table."""
    W, F = p.word_bits, p.frac_bits
    return data.StructLayout({
        "pixel": unsigned(_pixel_bits(p)), "axis": unsigned(2), "sign": unsigned(1),
        "oa": signed(W), "eb": signed(W), "ec": signed(W), "sb": signed(F + 2),
        "sc": signed(F + 2), "level": unsigned(_level_bits(p))})


def samples_layout(p) -> data.StructLayout:
    """What the PVM sends: the n plane samples (8-bit values, 0 outside the volume) and
    whether each is in front of the eye."""
    return data.StructLayout({
        "pixel": unsigned(_pixel_bits(p)), "sign": unsigned(1),
        "level": unsigned(_level_bits(p)),
        "v": data.ArrayLayout(unsigned(8), p.n), "front": unsigned(p.n)})


def leaf_layout(p) -> data.StructLayout:
    """One plane's leaf of the VCP tree: K (three channels) and alpha' as b-bit words."""
    b = p.bits
    return data.StructLayout({"k0": unsigned(b), "k1": unsigned(b), "k2": unsigned(b),
                              "a": unsigned(b)})


def leaves_layout(p) -> data.StructLayout:
    """What the LUTs send: each plane's K and alpha' as VCP words."""
    return data.StructLayout({"pixel": unsigned(_pixel_bits(p)), "sign": unsigned(1),
                              "leaf": data.ArrayLayout(leaf_layout(p), p.n)})


def pixel_layout(p) -> data.StructLayout:
    """What the VCP sends: the pixel and its composited K."""
    b = p.bits
    return data.StructLayout({"pixel": unsigned(_pixel_bits(p)), "k0": unsigned(b),
                              "k1": unsigned(b), "k2": unsigned(b)})
