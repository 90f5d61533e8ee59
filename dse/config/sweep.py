"""The sweep file (``sweeps/*.yaml``) as typed, frozen objects.

A sweep names a base machine model, optional scenes, and axes over machine
config keys; a design turns the axes into points.  Only the *shape* of the
file is checked here (keys, types, which keys go together); whether each
point is a valid machine is checked by ``dse.sweep.spec`` when the points are
expanded, before anything runs.  ``docs/sweeps.md`` documents every key.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Optional, Union

from pydantic import Discriminator, Field, Tag, model_validator

from .base import Node, Rule
from .keys import check_derived, check_executor, leaf_kind, machine_leaf, unknown_key_rule

__all__ = ["SweepConfig", "RangeAxis", "SWEEP_SCHEMA_VERSION", "DESIGNS", "SAMPLED_DESIGNS",
           "OUTPUTS", "MAX_POINTS"]

#: The sweep file format's version; a file with a larger ``schema_version`` is refused.
SWEEP_SCHEMA_VERSION = 1
#: How the axes become points (``dse.sweep.design``): the product, the i-th values, or samples.
DESIGNS = ("grid", "zip", "random", "lhs", "sobol")
#: Designs that draw ``samples`` points from the unit cube with ``seed``.
SAMPLED_DESIGNS = ("random", "lhs", "sobol")
#: What a point computes: its timing always; with ``image``/``image_error`` the renderer too.
OUTPUTS = ("timing", "image", "image_error")
#: More candidate points than this is surely a mistake (and would take hours to validate).
MAX_POINTS = 10_000_000

Scalar = Union[bool, int, float, str, None]


class RangeAxis(Node):
    """A numeric range: ``{from: A, to: B, steps: K, scale: linear | log}``.

    ``steps`` values from A to B inclusive (both ends exact).  Without ``steps``
    the range is continuous: only the sampled designs (random, lhs, sobol) can
    use it.  For an integer config key the values are rounded to integers.
    """
    from_: float = Field(alias="from")
    to: float
    steps: Optional[int] = Field(None, ge=1, le=MAX_POINTS)
    scale: Literal["linear", "log"] = "linear"

    @model_validator(mode="after")
    def _check(self) -> "RangeAxis":
        """A log range has positive ends; one step needs equal ends."""
        if self.scale == "log" and not (self.from_ > 0 and self.to > 0):
            raise Rule("from" if self.from_ <= 0 else "to",
                       self.from_ if self.from_ <= 0 else self.to,
                       "must be > 0 for scale: log")
        if self.steps == 1 and self.from_ != self.to:
            raise Rule("steps", 1, "steps: 1 gives one value, so from and to must be equal")
        return self


def _axis_form(value: Any) -> str:
    """The union tag of an axis: ``dict`` for a range mapping, ``list[values]`` otherwise."""
    # The tag names are ones dse.config.base drops from error paths, so errors read
    # axes.KEY.from, not axes.KEY.dict.
    return "dict" if isinstance(value, (dict, RangeAxis)) else "list[values]"


#: An axis: a list of values, or a range mapping (errors come from the form used only).
AxisSpec = Annotated[Union[Annotated[list[Scalar], Tag("list[values]")],
                           Annotated[RangeAxis, Tag("dict")]], Discriminator(_axis_form)]


class SweepConfig(Node):
    """A whole sweep file: a base model, scenes, a design over axes of machine keys,
    derived keys, constraints, the tier and the outputs.

    Rules between the keys: the sampled designs need ``samples`` and ``seed`` and at
    least one axis, the others take no ``samples``; every axis and derived key is a
    machine leaf, a range only for a numeric key, and with ``steps`` unless the design
    samples; ``zip`` needs axes of equal length; a key is swept or derived, not both.
    """
    schema_version: int = Field(SWEEP_SCHEMA_VERSION, ge=1, le=SWEEP_SCHEMA_VERSION)
    name: str = "sweep"
    description: str = ""
    model: Optional[str] = Field(None, description="base machine model, relative to the sweep "
                                                   "file (default: the built-in defaults)")
    scenes: Optional[list[str]] = Field(
        None, min_length=1, description="scene files relative to the sweep file, or 'standard' "
                                        "for the built-in view (default: [standard])")
    design: Literal[DESIGNS] = "grid"
    samples: Optional[int] = Field(None, ge=1, le=MAX_POINTS,
                                   description="points drawn by random, lhs and sobol")
    seed: Optional[int] = Field(None, ge=0, le=2**63 - 1)
    axes: dict[str, AxisSpec]
    derived: dict[str, Union[bool, int, float, str, None]] = Field(
        default_factory=dict, description="key -> expression (or constant, null too), in order")
    constraints: list[str] = Field(default_factory=list,
                                   description="expressions; a point is kept when all are true")
    fidelity: str = "analytic"
    outputs: list[Literal[OUTPUTS]] = Field(["timing"], min_length=1)
    executor: Optional[str] = Field(None, description="local | serial | a dask scheduler "
                                                      "address (tcp://HOST:PORT)")

    @model_validator(mode="before")
    @classmethod
    def _axis_shapes(cls, data: Any) -> Any:
        """Each axis is a list of scalars or a range mapping: clearer messages than the
        union's for the two common slips (a scalar for an axis, a list inside a list)."""
        axes = data.get("axes") if isinstance(data, dict) else None
        for key, value in (axes.items() if isinstance(axes, dict) else ()):
            if not isinstance(value, (list, dict)):
                raise Rule(f"axes.{key}", value, "must be a list of values or a range "
                           "{from: A, to: B, steps: K, scale: linear | log}")
            for i, v in enumerate(value if isinstance(value, list) else ()):
                if isinstance(v, (list, dict)):
                    raise Rule(f"axes.{key}[{i}]", v, "must be a number, a string, true/false "
                               "or null")
        return data

    @model_validator(mode="after")
    def _check(self) -> "SweepConfig":
        """The rules between the keys (see the class docstring); raises :class:`Rule`."""
        sampled = self.design in SAMPLED_DESIGNS
        if sampled and self.samples is None:
            raise Rule("samples", None, f"is required with design: {self.design}")
        if sampled and self.seed is None:
            raise Rule("seed", None, f"is required with design: {self.design} (so the points "
                       "are reproducible)")
        if not sampled and self.samples is not None:
            raise Rule("samples", self.samples, f"belongs to the sampled designs "
                       f"({', '.join(SAMPLED_DESIGNS)}), not design: {self.design}")
        if sampled and not self.axes:
            raise Rule("axes", {}, f"design: {self.design} needs at least one axis")
        for key, axis in self.axes.items():
            ann = machine_leaf(key)
            if ann is None:
                raise Rule(f"axes.{key}", None, unknown_key_rule(key))
            if isinstance(axis, list) and not axis:
                raise Rule(f"axes.{key}", [], "needs at least one value")
            if isinstance(axis, RangeAxis):
                if leaf_kind(ann) not in ("int", "float"):
                    raise Rule(f"axes.{key}", None, f"is a {leaf_kind(ann)} key, so it takes a "
                               "list of values, not a numeric range")
                if axis.steps is None and not sampled:
                    raise Rule(f"axes.{key}.steps", None, f"is required with design: "
                               f"{self.design} (only random, lhs and sobol sample a "
                               "continuous range)")
        if self.design == "zip" and self.axes:
            lengths = {k: (len(a) if isinstance(a, list) else a.steps)
                       for k, a in self.axes.items()}
            first = next(iter(lengths))
            for key, length in lengths.items():
                if length != lengths[first]:
                    raise Rule(f"axes.{key}", None, f"has {length} values but axes.{first} has "
                               f"{lengths[first]}; design: zip needs axes of equal length")
        check_derived(self.derived, self.axes, "an axis", "swept")
        if len(set(self.outputs)) != len(self.outputs):
            raise Rule("outputs", list(self.outputs), "lists an output twice")
        check_executor(self.executor)
        return self
