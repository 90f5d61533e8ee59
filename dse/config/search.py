"""The search file (``sweeps/search-*.yaml``) as typed, frozen objects.

A search names a base model, its workloads (``scenes``), the design space
(``parameters``), derived keys and constraints as in sweeps, the objectives,
and how many evaluations each workload may spend (``budget``).  Only the
file's shape is checked here; :mod:`dse.optimize.spec` checks the names in
expressions and objectives, and resolves the model and the scenes.
``docs/optimize.md`` documents every key.

A parameter's value stays within its key's own rules too: a proposed design that
is not a valid machine is refused when the point is resolved (and costs no budget).
"""

from __future__ import annotations

from typing import Any, Literal, Optional, Union

from pydantic import Field, model_validator

from .base import Node, Rule
from .keys import check_derived, check_executor, leaf_kind, machine_leaf, unknown_key_rule

__all__ = ["SearchConfig", "Parameter", "SEARCH_SCHEMA_VERSION", "ALGORITHMS", "MAX_BUDGET",
           "DEFAULT_BATCH", "SCREEN_TIERS", "MAX_SCREEN", "DEFAULT_SCREEN_SAMPLES", "MAX_LEVELS"]

#: The search file format's version; a file with a larger ``schema_version`` is refused.
SEARCH_SCHEMA_VERSION = 1
#: ``auto`` is ``pareto-local`` on a finite space (every parameter a list of choices or a
#: whole-number range of at most MAX_LEVELS values), ``tpe`` otherwise; ``pareto-local``
#: is Pareto local search steered by a surrogate (dse.optimize.pareto_local); ``tpe``
#: Optuna's multi-objective TPE; ``random`` Optuna's random sampler (a baseline).
ALGORITHMS = ("auto", "pareto-local", "tpe", "random")
#: The tiers a search may screen its space with (``screen:``).
SCREEN_TIERS = ("analytic", "vector")
#: The most designs a screen times (a finite space's every design, or a sample).
MAX_SCREEN = 100_000
#: The designs screened of an infinite space when ``screen_samples`` is not given.
DEFAULT_SCREEN_SAMPLES = 1000
#: A whole-number range of at most this many values counts as a list of levels.
MAX_LEVELS = 64
#: The most evaluations a search may ask for per workload.
MAX_BUDGET = 100_000
#: Proposals per round (the same whatever the executor, so results never depend on it).
DEFAULT_BATCH = 8

Scalar = Union[bool, int, float, str]


class Parameter(Node):
    """One design parameter: ``{low, high[, integer, log]}`` or ``{choices: [...]}``.

    A range has ``low < high`` (both whole with ``integer``, ``low > 0`` with ``log``);
    a list of choices takes none of the range's keys and lists no value twice.
    """
    low: Optional[float] = None
    high: Optional[float] = None
    integer: bool = False
    log: bool = False
    choices: Optional[list[Scalar]] = Field(None, min_length=1)

    @model_validator(mode="after")
    def _check(self) -> "Parameter":
        """A range or a list of choices, well formed (see the class docstring)."""
        if self.choices is not None:
            for k in ("low", "high"):
                if getattr(self, k) is not None:
                    raise Rule(k, getattr(self, k), "goes with low/high ranges, not with "
                               "choices (a parameter is a range or a list of choices)")
            if self.integer or self.log:
                raise Rule("integer" if self.integer else "log", True,
                           "goes with low/high ranges, not with choices")
            if len({repr(c) for c in self.choices}) != len(self.choices):
                raise Rule("choices", list(self.choices), "lists a value twice")
            return self
        if self.low is None or self.high is None:
            raise Rule("low" if self.low is None else "high", None,
                       "is required (a parameter is {low: A, high: B} or {choices: [...]})")
        if not self.low < self.high:
            raise Rule("high", self.high, f"must be > low = {self.low:g}")
        if self.log and self.low <= 0:
            raise Rule("low", self.low, "must be > 0 with log: true")
        if self.integer and not (float(self.low).is_integer() and float(self.high).is_integer()):
            raise Rule("low", self.low, "low and high must be whole numbers with integer: true")
        return self


class SearchConfig(Node):
    """A whole search file: a base model, its workloads (``scenes``), the parameters,
    derived keys and constraints, the objectives and the budget per workload.

    Rules between the keys: every parameter and derived key is a machine leaf; a range
    only for a numeric key, with ``integer: true`` for an integer key; a key is searched
    or derived, not both; a workload is listed once; ``screen_samples`` only with
    ``screen`` on a space that is not a finite grid, and a screened grid of at most
    MAX_SCREEN designs.
    """
    schema_version: int = Field(SEARCH_SCHEMA_VERSION, ge=1, le=SEARCH_SCHEMA_VERSION)
    name: str = "search"
    description: str = ""
    model: Optional[str] = None
    scenes: list[str] = Field(default_factory=lambda: ["standard"], min_length=1)
    parameters: dict[str, Parameter] = Field(min_length=1)
    derived: dict[str, Union[bool, int, float, str, None]] = Field(default_factory=dict)
    constraints: list[str] = Field(default_factory=list)
    objectives: dict[str, Literal["min", "max"]] = Field(min_length=1)
    budget: int = Field(ge=1, le=MAX_BUDGET)
    algorithm: Literal[ALGORITHMS] = "auto"
    seed: int = Field(0, ge=0, le=2**31 - 1)
    fidelity: str = "auto"
    batch: int = Field(DEFAULT_BATCH, ge=1, le=1024)
    executor: Optional[str] = None
    screen: Optional[Literal[SCREEN_TIERS]] = None
    screen_samples: Optional[int] = Field(None, ge=1, le=MAX_SCREEN)

    def levels(self) -> Optional[list]:
        """The values of each parameter when the space is a finite grid (every parameter
        a list of choices or a whole-number range of at most MAX_LEVELS values), else
        None."""
        out = []
        for p in self.parameters.values():
            if p.choices is not None:
                out.append(list(p.choices))
            elif p.integer and not p.log and p.high - p.low + 1 <= MAX_LEVELS:
                out.append(list(range(int(p.low), int(p.high) + 1)))
            else:
                return None
        return out

    @model_validator(mode="before")
    @classmethod
    def _shapes(cls, data: Any) -> Any:
        """Each parameter is a mapping (a clearer message than the node's own)."""
        params = data.get("parameters") if isinstance(data, dict) else None
        for key, value in (params.items() if isinstance(params, dict) else ()):
            if not isinstance(value, dict):
                raise Rule(f"parameters.{key}", value, "must be a mapping: {low: A, high: B} "
                           "(add integer: true or log: true) or {choices: [...]}")
        return data

    @model_validator(mode="after")
    def _check(self) -> "SearchConfig":
        """The rules between the keys (see the class docstring); raises :class:`Rule`."""
        for key, p in self.parameters.items():
            ann = machine_leaf(key)
            if ann is None:
                raise Rule(f"parameters.{key}", None, unknown_key_rule(key))
            kind = leaf_kind(ann)
            if p.choices is None and kind not in ("int", "float"):
                raise Rule(f"parameters.{key}", None, f"is a {kind} key, so it takes "
                           "{choices: [...]}, not a numeric range")
            if p.choices is None and kind == "int" and not p.integer:
                raise Rule(f"parameters.{key}.integer", False, "must be true: the key takes "
                           "whole numbers")
        check_derived(self.derived, self.parameters, "a parameter", "searched")
        check_executor(self.executor)
        if len(set(self.scenes)) != len(self.scenes):
            raise Rule("scenes", list(self.scenes), "lists a workload twice")
        self._check_screen()
        return self

    def _check_screen(self) -> None:
        """``screen_samples`` goes with ``screen`` on a space that is not a finite grid;
        a finite grid screened has at most MAX_SCREEN designs."""
        levels = self.levels()
        if self.screen_samples is not None:
            if self.screen is None:
                raise Rule("screen_samples", self.screen_samples, "goes with screen: "
                           "analytic | vector (the designs a screen times)")
            if levels is not None:
                raise Rule("screen_samples", self.screen_samples, "is for a space that is "
                           "not a finite grid: every design of this one is screened")
        if self.screen is not None and levels is not None:
            size = 1
            for lv in levels:
                size *= len(lv)
            if size > MAX_SCREEN:
                raise Rule("screen", self.screen, f"would time all {size:,} designs of the "
                           f"space, more than {MAX_SCREEN:,}: narrow the parameters")
