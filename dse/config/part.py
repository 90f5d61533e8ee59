"""A part file (``models/parts/*.yaml``): one memory chip or FPGA, every figure sourced.

A memory part (``kind: sram | dram``) gives ``capacity_bits``, ``width_bits`` (data
pins), ``cycle_ns`` (random read cycle), ``active_power_w`` (one chip while it
cycles), ``standby_power_w`` (one chip while it does not), ``price_usd`` (one chip)
and ``year`` (of the price).  An FPGA part (``kind: fpga``) gives ``luts``, ``ffs``,
``brams``, ``dsps``, ``static_power_w``, ``typical_power_w`` (at its stated fill and
clock), ``price_usd`` and ``year``.  ``sources`` maps every figure (every key above
but ``year``, whose source is the price's) to where it comes from: a data sheet and
its page, a publication, or ``assumption: <reason>``.  The file's ``name`` is its
file name without ``.yaml``.

A reference to a part (``memory.part``, ``logic.part``) is a shipped part's name
(``hm628128-10``: ``models/parts/hm628128-10.yaml``) or a path to a part file;
:func:`anchor_part_ref` makes a relative path absolute against the folder of the file
that wrote it, and :func:`load_part` reads and validates the file (cached by path and
modification time).
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Literal, Optional

from pydantic import Field, model_validator

from ..errors import InputError
from .base import Node, Rule, validate

__all__ = ["MemoryPart", "FpgaPart", "PART_SCHEMA_VERSION", "load_part", "part_path",
           "anchor_part_ref", "is_part_name", "PART_KEYS"]

#: The part file format's version; a file with a larger ``schema_version`` is refused.
PART_SCHEMA_VERSION = 1
#: The machine keys that name a part.
PART_KEYS = ("memory.part", "logic.part")

_MEMORY_FIGURES = ("capacity_bits", "width_bits", "cycle_ns", "active_power_w",
                   "standby_power_w", "price_usd")
_FPGA_FIGURES = ("luts", "ffs", "brams", "dsps", "static_power_w", "typical_power_w",
                 "price_usd")


def _check_sources(figures: tuple[str, ...], sources: dict[str, str]) -> None:
    """Every figure has a non-empty source, and every source names a figure (or year)."""
    for key in figures:
        text = sources.get(key)
        if text is None:
            raise Rule(f"sources.{key}", None, "is required: every figure names its source "
                       "(a data sheet and its page, a publication, or 'assumption: <reason>')")
        if not text.strip():
            raise Rule(f"sources.{key}", text, "must not be empty")
    for key in sources:
        if key not in figures and key != "year":
            raise Rule(f"sources.{key}", sources[key],
                       f"names no figure of this part (figures: {', '.join(figures)}, year)")


class _Part(Node):
    """What every part file has."""
    schema_version: int = Field(..., ge=1, le=PART_SCHEMA_VERSION)
    name: str = Field(..., min_length=1, max_length=100)
    description: str = ""
    price_usd: float = Field(..., gt=0, le=1e9, description="one chip or device, US dollars")
    year: int = Field(..., ge=1950, le=2100, description="the year of the price")
    sources: dict[str, str]


class MemoryPart(_Part):
    """A memory chip: static RAM or DRAM (see the module docstring)."""
    kind: Literal["sram", "dram"]
    capacity_bits: int = Field(..., ge=1, le=1 << 50, description="bits in one chip")
    width_bits: int = Field(..., ge=1, le=1024, description="data pins")
    cycle_ns: float = Field(..., gt=0, le=1e9, description="random read cycle")
    active_power_w: float = Field(..., ge=0, le=1e4, description="one chip while it cycles")
    standby_power_w: float = Field(..., ge=0, le=1e4,
                                   description="one chip while it does not cycle")

    @model_validator(mode="after")
    def _rules(self) -> "MemoryPart":
        """Capacity is whole words; every figure has its source."""
        if self.capacity_bits % self.width_bits:
            raise Rule("capacity_bits", self.capacity_bits,
                       f"must be a whole number of {self.width_bits}-bit words")
        _check_sources(_MEMORY_FIGURES, self.sources)
        return self

    @property
    def words(self) -> int:
        """Addressable words of one chip: capacity / width."""
        return self.capacity_bits // self.width_bits


class FpgaPart(_Part):
    """An FPGA: its resources, power and price (see the module docstring)."""
    kind: Literal["fpga"]
    luts: int = Field(..., ge=1, le=1 << 40, description="4-input LUTs")
    ffs: int = Field(..., ge=1, le=1 << 40, description="flip-flops")
    brams: int = Field(..., ge=0, le=1 << 30, description="block RAMs (of the fit's size)")
    dsps: int = Field(..., ge=0, le=1 << 30, description="multiplier (DSP) blocks")
    static_power_w: float = Field(..., ge=0, le=1e4, description="the device idle")
    typical_power_w: float = Field(..., ge=0, le=1e4,
                                   description="the device at its stated fill and clock")

    @model_validator(mode="after")
    def _rules(self) -> "FpgaPart":
        """Every figure has its source."""
        _check_sources(_FPGA_FIGURES, self.sources)
        return self


Part = MemoryPart | FpgaPart
_KINDS = {"sram": MemoryPart, "dram": MemoryPart, "fpga": FpgaPart}


def is_part_name(ref: str) -> bool:
    """True when ``ref`` is a part's name (no folder, no ``.yaml``), not a path."""
    return "/" not in ref and "\\" not in ref and not ref.endswith((".yaml", ".yml"))


def part_path(ref: str) -> Path:
    """The file of part reference ``ref``: ``models/parts/<ref>.yaml`` of the shipped
    models for a name, else ``ref`` itself."""
    if is_part_name(ref):
        from ..io.shipped import models_dir
        return models_dir() / "parts" / f"{ref}.yaml"
    return Path(ref)


def anchor_part_ref(ref, base_dir: Optional[Path]):
    """``ref`` with a relative path made absolute against ``base_dir`` (the folder of the
    file that wrote it); a name, an absolute path, None and non-strings unchanged."""
    if not isinstance(ref, str) or is_part_name(ref) or base_dir is None:
        return ref
    p = Path(ref)
    return ref if p.is_absolute() else str((Path(base_dir) / p).resolve())


def load_part(ref: str, source: str = "", key: str = "") -> Part:
    """The part that ``ref`` names, validated.  A missing file is an InputError naming
    ``source`` and ``key`` (where ``ref`` was written); a bad file one naming the part
    file, the key, the value and the rule."""
    path = part_path(ref)
    try:
        stamp = path.stat().st_mtime_ns
    except OSError:
        what = "no shipped part of that name" if is_part_name(ref) else "part file not found"
        raise InputError(what, source=source or None, key=key, value=ref,
                         fix=f"looked for {path}") from None
    return _load(str(path), stamp)


@functools.lru_cache(maxsize=64)
def _load(path: str, stamp: int) -> Part:
    """The part file at ``path`` (cached by path and modification time ``stamp``)."""
    from .load import read_yaml_file
    data = read_yaml_file(path)
    if not isinstance(data, dict):
        raise InputError("the top level must be a mapping of keys to values", source=path,
                         value=data)
    kind = data.get("kind")
    if kind not in _KINDS:
        raise InputError(f"must be one of {', '.join(_KINDS)}", source=path, key="kind",
                         value=kind if "kind" in data else "(missing)")
    part = validate(_KINDS[kind], data, path)
    stem = Path(path).stem
    if part.name != stem:
        raise InputError(f"must be the file's name, {stem!r}", source=path, key="name",
                         value=part.name)
    return part
