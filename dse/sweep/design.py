"""Axes and designs: from a sweep's axes to a stream of value tuples.

``grid`` is the Cartesian product (file order, the last axis varies
fastest), ``zip`` takes the i-th value of every axis, and the sampled designs
(``random``, ``lhs``, ``sobol``) draw points u in [0, 1)^d and map each
coordinate onto its axis.  Everything is a generator except the Latin
hypercube and Sobol matrices (``samples`` x axes floats), which scipy builds
whole.  The same sweep and seed always give the same points, in the same order.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any, Iterator, Optional

import numpy as np

from ..config.keys import leaf_kind, machine_leaf
from ..config.sweep import RangeAxis, SweepConfig

__all__ = ["Axis", "build_axes", "design_size", "design_points"]

_RANDOM_BLOCK = 4096   # rows drawn at a time by design: random (the values do not depend on it)


@dataclass(frozen=True)
class Axis:
    """One swept key: its finite values, or a continuous range (sampled designs only)."""
    key: str
    kind: str                      # int | float | bool | str | choice
    values: Optional[tuple] = None
    range: Optional[RangeAxis] = None

    def at_unit(self, u: float) -> Any:
        """The axis value for a coordinate u in [0, 1) of a sampled design."""
        if self.values is not None:
            return self.values[min(int(u * len(self.values)), len(self.values) - 1)]
        r = self.range
        if r.scale == "log":
            v = r.from_ * (r.to / r.from_) ** u
        else:
            v = r.from_ + u * (r.to - r.from_)
        return _as_kind(v, self.kind)


def _as_kind(v: Any, kind: str) -> Any:
    """A numeric value as the config key wants it: ints rounded, floats as float."""
    if kind == "int":
        return int(round(v))
    if kind == "float":
        return float(v)
    return v


def _range_values(r: RangeAxis, kind: str) -> tuple:
    """``steps`` values from ``from`` to ``to``, both ends exact."""
    k = r.steps
    if k == 1:
        return (_as_kind(r.from_, kind),)
    out = []
    for i in range(k):
        if i == 0:
            v = r.from_
        elif i == k - 1:
            v = r.to
        elif r.scale == "log":
            v = r.from_ * (r.to / r.from_) ** (i / (k - 1))
        else:
            v = r.from_ + (r.to - r.from_) * i / (k - 1)
        out.append(_as_kind(v, kind))
    return tuple(out)


def _list_value(v: Any, kind: str) -> Any:
    """A listed value as its key stores it: an int for a float key becomes a float,
    so that 100 and 100.0 give one point (and one hash)."""
    if kind == "float" and isinstance(v, int) and not isinstance(v, bool):
        return float(v)
    return v


def build_axes(cfg: SweepConfig) -> list[Axis]:
    """The sweep's axes, typed by the config key each one sets."""
    axes = []
    for key, spec in cfg.axes.items():
        kind = leaf_kind(machine_leaf(key))
        if isinstance(spec, RangeAxis):
            values = _range_values(spec, kind) if spec.steps is not None else None
            axes.append(Axis(key, kind, values, spec))
        else:
            axes.append(Axis(key, kind, tuple(_list_value(v, kind) for v in spec)))
    return axes


def design_size(cfg: SweepConfig, axes: list[Axis]) -> int:
    """How many design points the design gives (before constraints and scenes)."""
    if cfg.design == "grid":
        return math.prod(len(a.values) for a in axes)
    if cfg.design == "zip":
        return len(axes[0].values) if axes else 1
    return cfg.samples


def _unit_points(cfg: SweepConfig, d: int) -> Iterator[np.ndarray]:
    """Rows of u in [0, 1)^d for the sampled designs, in order."""
    rng = np.random.default_rng(cfg.seed)
    if cfg.design == "random":
        left = cfg.samples
        while left:
            block = rng.random((min(left, _RANDOM_BLOCK), d))
            left -= block.shape[0]
            yield from block
        return
    from scipy.stats import qmc
    if cfg.design == "lhs":
        yield from qmc.LatinHypercube(d, rng=rng).random(cfg.samples)
        return
    # Sobol points come in blocks of 2^m; the first `samples` of a 2^m block are the
    # sequence's first points (asking scipy for a non-power of two only adds a warning).
    m = max(0, math.ceil(math.log2(cfg.samples)))
    yield from qmc.Sobol(d, rng=rng).random_base2(m)[: cfg.samples]


def design_points(cfg: SweepConfig, axes: list[Axis]) -> Iterator[tuple]:
    """Value tuples (one value per axis, in axis order), design point by design point."""
    if cfg.design == "grid":
        yield from itertools.product(*(a.values for a in axes))
    elif cfg.design == "zip":
        if not axes:
            yield ()
        else:
            yield from zip(*(a.values for a in axes))
    else:
        for row in _unit_points(cfg, len(axes)):
            yield tuple(a.at_unit(float(u)) for a, u in zip(axes, row))
