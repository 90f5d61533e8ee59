"""The forward model: parameter values and a configuration to a predicted quantity.

A :class:`Point` is one configuration (an observation's or a prediction's):
the base machine with the point's overrides, validated once, and its scene.
:class:`Forward` puts a parameter vector into a point's machine and asks a
fidelity tier for the quantity.

Why it is fast enough for MCMC: the free parameters are float keys, and no
float key changes the ray counts (they depend on ``volume.n``,
``screen.width``/``height`` and ``rdp.culling`` only), so each point's ray
counts are computed once, by :mod:`dse.calibrate.problem`.  For a parameter
vector only the config nodes holding a parameter are re-validated (their field
rules and validators run; the nodes above them are copied), which is about 10x
cheaper than re-validating the whole machine.  The analytic tier then needs the
unit timings and the two counts; any other tier runs through
:func:`dse.tiers.run_tier` on the point's ray stream from :func:`dse.sweep.cache.stream`
(the sweeps' cache, in each process: built once per scene, screen, culling, n and
:func:`dse.machine.dispatch.stream_key`, the most recent few kept; a page-mode DRAM's
stream carries its cycle times, so a parameter can change it there).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

from pydantic import ValidationError

from ..config.calibration import SceneRef
from ..config.machine import MachineConfig
from ..machine.timing import machine_timing
from ..sweep import cache
from ..tiers.result import PS
from ..tiers.analytic import analytic_frame_ps

__all__ = ["Point", "Forward"]


@dataclass(frozen=True)
class Point:
    """One configuration to evaluate.

    config: the base model with the point's overrides and the parameters at
    their reference values (validated); scene: its scene; quantity and unit: what
    is predicted (``unit`` for unit_time_s only); pixels/dispatched: its ray counts.
    """
    label: str
    where: str                 # where it is in the calibration file, for messages
    config: MachineConfig
    scene: SceneRef
    quantity: str              # frame_time_s | frames_per_s | unit_time_s
    unit: Optional[str]
    pixels: int
    dispatched: int


class Forward:
    """Predicts a point's quantity for parameter values (in the keys' own units)."""

    def __init__(self, keys: Sequence[str], fidelity: str) -> None:
        """A forward model over the parameter ``keys`` (dotted float keys) on tier
        ``fidelity``; the keys are grouped by the config node that holds them."""
        self.keys = tuple(keys)
        self.fidelity = fidelity
        groups: dict[tuple[str, ...], list[tuple[int, str]]] = {}
        for i, key in enumerate(self.keys):
            *parent, leaf = key.split(".")
            groups.setdefault(tuple(parent), []).append((i, leaf))
        self._groups = tuple((parent, tuple(leaves)) for parent, leaves in groups.items())

    def configure(self, base: MachineConfig, values: Sequence[float]) -> Optional[MachineConfig]:
        """``base`` with each key set to its value; None when the machine schema refuses one."""
        # updates[path] = {field: new value} for the node at ``path``; the nodes holding a
        # parameter are re-validated, their ancestors copied with the new children, the
        # deepest first, so the root is copied once whatever the number of parameters.
        updates: dict[tuple[str, ...], dict] = {}
        validated: set[tuple[str, ...]] = set()
        for parent, leaves in self._groups:
            updates[parent] = {leaf: float(values[i]) for i, leaf in leaves}
            validated.add(parent)
        while updates:
            path = max(updates, key=len)
            node = base
            for part in path:
                node = node.__dict__[part]
            changes = updates.pop(path)
            if path in validated:
                # __dict__ holds exactly the fields (extra keys are forbidden); faster than
                # dict(node), which goes through pydantic's __iter__.
                try:
                    new = type(node).model_validate({**node.__dict__, **changes})
                except ValidationError:
                    return None
            else:
                new = node.model_copy(update=changes)
            if not path:
                return new
            updates.setdefault(path[:-1], {})[path[-1]] = new
        return base   # no parameters

    def prepare(self, base: MachineConfig, values: Sequence[float]):
        """(machine, its unit timing) for ``values``; None when they are invalid.

        What several points with the same machine share: the unit timings are
        computed once per machine, whatever the number of observations on it.
        """
        cfg = self.configure(base, values)
        if cfg is None:
            return None
        return cfg, machine_timing(cfg)

    def evaluate(self, point: Point, prepared) -> float:
        """The point's quantity from :meth:`prepare`'s result (s, or frames/s)."""
        cfg, timing = prepared
        if self.fidelity == "analytic":    # from the unit timings and the ray counts alone
            if point.quantity == "unit_time_s":
                return timing.unit(point.unit).interval_ps * PS
            frame_ps = analytic_frame_ps(timing, point.pixels, point.dispatched)[0]
        else:
            from ..tiers.dispatch import run_tier   # on the cached stream: no geometry per call
            result = run_tier(self.fidelity, timing, cache.stream(point.scene, cfg))
            if point.quantity == "unit_time_s":
                return result.units[point.unit].interval_ps * PS
            frame_ps = result.frame_time_ps
        if point.quantity == "frames_per_s":
            return 1.0 / (frame_ps * PS) if frame_ps > 0 else float("inf")
        return frame_ps * PS

    def predict(self, point: Point, values: Sequence[float]) -> Optional[float]:
        """The point's quantity at ``values``; None when they make an invalid machine."""
        prepared = self.prepare(point.config, values)
        return None if prepared is None else self.evaluate(point, prepared)

    def predict_many(self, points: Sequence[Point], values: Sequence[float]
                     ) -> Optional[list[float]]:
        """Every point's quantity at ``values`` (None if invalid for any point).

        Points built on the same machine object (see ``problem.build_points``)
        share one :meth:`prepare`.
        """
        shared: dict[int, object] = {}
        out = []
        for point in points:
            key = id(point.config)
            if key not in shared:
                shared[key] = self.prepare(point.config, values)
            prepared = shared[key]
            if prepared is None:
                return None
            out.append(self.evaluate(point, prepared))
        return out
