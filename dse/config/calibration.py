"""The calibration file (``sweeps/calibrate/*.yaml``) as typed, frozen objects.

A calibration names a base machine model, free parameters (float machine keys
with priors), observations (machine overrides, a measured quantity and its
uncertainty), the sampler's settings and, optionally, configurations to
predict.  Only the file's shape and the rules between its keys are checked
here; whether each observation's overrides make a valid machine is checked
when the problem is built (``dse.calibrate.problem``), before any sampling.
``docs/calibration.md`` documents every key.
"""

from __future__ import annotations

import itertools
import os
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Optional, Union

from pydantic import Field, field_validator, model_validator

from ..errors import InputError
from .base import Node, Rule, dump, validate
from .keys import machine_leaf, machine_leaves, unknown_key_rule
from .scene import SceneConfig

__all__ = ["CalibrationConfig", "PriorCfg", "ObservationCfg", "PredictCfg", "PredictPoint",
           "ConvergenceCfg", "CALIBRATION_SCHEMA_VERSION", "PRIORS", "QUANTITIES", "UNITS",
           "MOVES", "STANDARD_SCENE", "float_leaves", "load_calibration",
           "CalibrationFile", "SceneRef", "MAX_PREDICT_POINTS", "log_normal_mass",
           "calibration_from_data"]

#: The calibration file format's version; a larger ``schema_version`` is refused.
CALIBRATION_SCHEMA_VERSION = 1
#: Prior families (:class:`PriorCfg`).
PRIORS = ("uniform", "loguniform", "normal", "truncnormal")
#: Measured quantities: a frame's time, its rate, or one unit's time per ray (its interval).
QUANTITIES = ("frame_time_s", "frames_per_s", "unit_time_s")
#: Units whose time per ray can be observed (the ray pipeline, upstream first).
UNITS = ("rdp", "pvm", "lut", "vcp", "sp")
#: emcee moves: differential evolution with snooker moves, or the stretch move.
MOVES = ("de", "stretch")
#: ``scene: standard`` is the built-in standard view of each configuration's n^3 volume.
STANDARD_SCENE = "standard"
#: The most configurations one ``predict`` section may list (points plus grid).
MAX_PREDICT_POINTS = 10_000

Scalar = Union[bool, int, float, str, None]


# --- machine keys ---------------------------------------------------------------------------

def _is_float(annotation: Any) -> bool:
    """True for a float leaf (``float`` or ``Optional[float]``)."""
    if annotation is float:
        return True
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    return typing.get_origin(annotation) is Union and args == [float]


def float_leaves() -> list[str]:
    """The machine keys a calibration can sample: every float leaf (``memory.cycle_ns``, ...)."""
    return [k for k in machine_leaves() if _is_float(machine_leaf(k))]


def _check_set_keys(where: str, overrides: dict) -> None:
    """Every key of ``overrides`` is a machine leaf; else :class:`Rule` at ``where.KEY``."""
    for key in overrides:
        if machine_leaf(key) is None:
            raise Rule(f"{where}.{key}", None, unknown_key_rule(key))


# --- parameters -----------------------------------------------------------------------------

class PriorCfg(Node):
    """One free parameter's prior: ``{prior: uniform | loguniform | normal | truncnormal, ...}``.

    uniform and loguniform take ``low`` and ``high``; normal takes ``mean`` and
    ``sd``; truncnormal takes ``mean``, ``sd`` and at least one of ``low``,
    ``high``.  Values are in the key's own unit (``vcp.node_latency_ns``: ns).
    """
    prior: Literal[PRIORS]
    low: Optional[float] = None
    high: Optional[float] = None
    mean: Optional[float] = None
    sd: Optional[float] = None

    @model_validator(mode="after")
    def _check(self) -> "PriorCfg":
        """Each family's keys, and a representable mass inside a truncated normal's bounds."""
        kind = self.prior
        bounded = kind in ("uniform", "loguniform")
        gaussian = kind in ("normal", "truncnormal")
        for key in ("low", "high"):
            if bounded and getattr(self, key) is None:
                raise Rule(key, None, f"is required with prior: {kind}")
        for key in ("mean", "sd"):
            if gaussian and getattr(self, key) is None:
                raise Rule(key, None, f"is required with prior: {kind}")
            if bounded and getattr(self, key) is not None:
                raise Rule(key, getattr(self, key), f"belongs to the normal and truncnormal "
                           f"priors, not prior: {kind}")
        if kind == "normal":
            for key in ("low", "high"):
                if getattr(self, key) is not None:
                    raise Rule(key, getattr(self, key), "a normal prior has no bounds; use "
                               "prior: truncnormal for a bounded one")
        if kind == "truncnormal" and self.low is None and self.high is None:
            raise Rule("low", None, "prior: truncnormal needs low, high or both (without "
                       "bounds it is prior: normal)")
        if gaussian and self.sd <= 0:
            raise Rule("sd", self.sd, "must be > 0")
        if self.low is not None and self.high is not None and not self.low < self.high:
            what = "zero width" if self.low == self.high else "low above high"
            raise Rule("low", self.low, f"must be < high = {self.high} ({what})")
        if kind == "loguniform" and self.low <= 0:
            raise Rule("low", self.low, "must be > 0 for prior: loguniform")
        if kind == "truncnormal":
            import math
            a = -math.inf if self.low is None else (self.low - self.mean) / self.sd
            b = math.inf if self.high is None else (self.high - self.mean) / self.sd
            # The mass inside the bounds must be representable, or the prior is degenerate.
            if not log_normal_mass(a, b) > -700:
                raise Rule("mean", self.mean, "puts no representable probability inside "
                           "[low, high]: move mean towards the bounds or widen sd")
        return self


def log_normal_mass(a: float, b: float) -> float:
    """log(Phi(b) - Phi(a)) for a < b (either may be infinite), accurate in the far tails."""
    import math
    from scipy.special import log_ndtr
    if a == -math.inf:
        return float(log_ndtr(b))
    if b == math.inf:
        return float(log_ndtr(-a))
    if a > 0:   # both in the upper tail: use the mirror image in the lower tail
        a, b = -b, -a
    la, lb = float(log_ndtr(a)), float(log_ndtr(b))
    if la == -math.inf:
        return lb
    return lb + math.log1p(-math.exp(la - lb))


# --- observations ---------------------------------------------------------------------------

def _quantity_of(node) -> str:
    """The one measured quantity ``node`` gives; :class:`Rule` when there is none or more."""
    given = [q for q in QUANTITIES if getattr(node, q) is not None]
    if len(given) != 1:
        raise Rule("" if not given else given[1], None,
                   f"needs exactly one measured quantity of {', '.join(QUANTITIES)}"
                   + (f" (got {', '.join(given)})" if given else ""))
    return given[0]


class ObservationCfg(Node):
    """One measurement: machine overrides, a measured quantity and its uncertainty.

    Exactly one of ``frame_time_s``, ``frames_per_s``, ``unit_time_s`` (with
    ``unit``: the unit's time per ray); exactly one of ``sigma_s`` (for the
    times), ``sigma_frames_per_s`` (for a rate) or ``sigma_rel`` (a fraction
    of the measured value).
    """
    set_: dict[str, Scalar] = Field(default_factory=dict, alias="set")
    scene: Optional[str] = Field(None, description="'standard' or a scene file relative to "
                                                   "the calibration file; default: the "
                                                   "top-level scene")
    label: Optional[str] = None
    frame_time_s: Optional[float] = None
    frames_per_s: Optional[float] = None
    unit_time_s: Optional[float] = None
    unit: Optional[Literal[UNITS]] = None
    sigma_s: Optional[float] = None
    sigma_frames_per_s: Optional[float] = None
    sigma_rel: Optional[float] = None

    @model_validator(mode="after")
    def _check(self) -> "ObservationCfg":
        """One positive quantity, ``unit`` with unit_time_s only, one positive sigma of the
        quantity's kind (a time's in s, a rate's in frames/s, or relative)."""
        q = _quantity_of(self)
        value = getattr(self, q)
        if not value > 0:
            raise Rule(q, value, "must be > 0")
        if q == "unit_time_s" and self.unit is None:
            raise Rule("unit", None, f"is required with unit_time_s (one of {', '.join(UNITS)})")
        if q != "unit_time_s" and self.unit is not None:
            raise Rule("unit", self.unit, "belongs to unit_time_s")
        sigmas = [k for k in ("sigma_s", "sigma_frames_per_s", "sigma_rel")
                  if getattr(self, k) is not None]
        if len(sigmas) != 1:
            raise Rule(sigmas[1] if sigmas else "sigma_s", None,
                       "needs exactly one uncertainty: sigma_s (for frame_time_s and "
                       "unit_time_s), sigma_frames_per_s (for frames_per_s) or sigma_rel "
                       "(a fraction of the measured value)")
        s = sigmas[0]
        if not getattr(self, s) > 0:
            raise Rule(s, getattr(self, s), "must be > 0 (an observation needs a positive "
                       "uncertainty)")
        if s == "sigma_s" and q == "frames_per_s":
            raise Rule(s, self.sigma_s, "is in seconds, but frames_per_s is a rate: give "
                       "sigma_frames_per_s or sigma_rel")
        if s == "sigma_frames_per_s" and q != "frames_per_s":
            raise Rule(s, self.sigma_frames_per_s, f"is a rate, but {q} is a time: give "
                       "sigma_s or sigma_rel")
        _check_set_keys("set", self.set_)
        return self

    @property
    def quantity(self) -> str:
        """Which quantity was measured (one of QUANTITIES)."""
        return next(q for q in QUANTITIES if getattr(self, q) is not None)

    @property
    def value(self) -> float:
        """The measured value, in the quantity's unit (s or frames/s)."""
        return float(getattr(self, self.quantity))

    @property
    def sigma(self) -> float:
        """The absolute uncertainty, in the quantity's unit (sigma_rel times the value)."""
        if self.sigma_rel is not None:
            return self.sigma_rel * self.value
        return float(self.sigma_s if self.sigma_s is not None else self.sigma_frames_per_s)


# --- predictions ----------------------------------------------------------------------------

class PredictPoint(Node):
    """A configuration to predict: overrides, an optional label, scene and published value."""
    set_: dict[str, Scalar] = Field(default_factory=dict, alias="set")
    scene: Optional[str] = None
    label: Optional[str] = None
    published: Optional[float] = Field(
        None, gt=0, description="a published or measured value (in the predicted quantity's "
                                "unit) shown beside the prediction")

    @model_validator(mode="after")
    def _check(self) -> "PredictPoint":
        """Its overrides are machine keys."""
        _check_set_keys("set", self.set_)
        return self


class PredictCfg(Node):
    """Posterior-predictive configurations: a list of points and/or a grid of axes.

    A bare list in the file is read as ``{points: [...]}``.
    """
    quantity: Literal[QUANTITIES] = "frame_time_s"
    unit: Optional[Literal[UNITS]] = None
    draws: int = Field(200, ge=1, le=100_000,
                       description="posterior samples pushed through the model")
    fidelity: Optional[str] = Field(None, description="default: the calibration's fidelity")
    scene: Optional[str] = None
    set_: dict[str, Scalar] = Field(default_factory=dict, alias="set")
    axes: dict[str, list[Scalar]] = Field(default_factory=dict)
    points: list[PredictPoint] = Field(default_factory=list)

    @model_validator(mode="before")
    @classmethod
    def _list_is_points(cls, data: Any) -> Any:
        """A bare list is the ``points``."""
        return {"points": data} if isinstance(data, list) else data

    @model_validator(mode="after")
    def _check(self) -> "PredictCfg":
        """Points or axes; ``unit`` with unit_time_s only; machine keys; at most
        MAX_PREDICT_POINTS configurations; a known fidelity."""
        if not self.points and not self.axes:
            raise Rule("", None, "needs points (a list of {set: ...}) or axes "
                       "({key: [values]}), or both")
        if self.quantity == "unit_time_s" and self.unit is None:
            raise Rule("unit", None, f"is required with quantity: unit_time_s (one of "
                       f"{', '.join(UNITS)})")
        if self.quantity != "unit_time_s" and self.unit is not None:
            raise Rule("unit", self.unit, "belongs to quantity: unit_time_s")
        _check_set_keys("set", self.set_)
        _check_set_keys("axes", self.axes)
        size = 1
        for key, values in self.axes.items():
            if not values:
                raise Rule(f"axes.{key}", [], "needs at least one value")
            size *= len(values)
        if size + len(self.points) > MAX_PREDICT_POINTS:
            raise Rule("axes", None, f"gives {size + len(self.points):,} points; at most "
                       f"{MAX_PREDICT_POINTS:,} are predicted")
        if self.fidelity is not None:
            _check_fidelity(self.fidelity)
        return self

    def grid(self) -> list[dict[str, Scalar]]:
        """The axes' points (full grid, first axis slowest), each with the common ``set``."""
        if not self.axes:
            return []
        keys = list(self.axes)
        return [{**self.set_, **dict(zip(keys, combo))}
                for combo in itertools.product(*(self.axes[k] for k in keys))]


# --- the file -------------------------------------------------------------------------------

def _check_fidelity(value: str) -> None:
    """``value`` is a tier name (:data:`dse.tiers.FIDELITIES`); else ValueError."""
    from ..tiers.dispatch import FIDELITIES
    if value not in FIDELITIES:
        raise ValueError(f"must be one of {', '.join(FIDELITIES)}")


class ConvergenceCfg(Node):
    """When a chain counts as converged (a posterior is reported only then)."""
    tau_multiple: float = Field(50.0, ge=50, le=1e6, description="kept steps per walker must be "
                                "at least this many integrated autocorrelation times")
    burn_tau_multiple: float = Field(2.0, ge=0, le=1e6, description="burn-in must be at least "
                                     "this many autocorrelation times")
    acceptance_min: float = Field(0.1, gt=0, lt=1)
    acceptance_max: float = Field(0.9, gt=0, le=1)

    @model_validator(mode="after")
    def _check(self) -> "ConvergenceCfg":
        """``acceptance_min < acceptance_max``."""
        if not self.acceptance_min < self.acceptance_max:
            raise Rule("acceptance_min", self.acceptance_min,
                       f"must be < acceptance_max = {self.acceptance_max}")
        return self


class CalibrationConfig(Node):
    """A whole calibration file: a base model and scene, common overrides (``set``), the
    free parameters with their priors, the observations, the sampler's settings and,
    optionally, the configurations to predict.

    Rules between the keys: parameters are float machine keys; no override (common, an
    observation's or a prediction's) fixes a free parameter; ``walkers >= max(4, 2 x
    parameters)``; ``burn < steps``.
    """
    schema_version: int = Field(CALIBRATION_SCHEMA_VERSION, ge=1, le=CALIBRATION_SCHEMA_VERSION)
    name: Optional[str] = Field(None, description="default: the file's name without .yaml")
    description: str = ""
    model: Optional[str] = Field(None, description="base machine model, relative to the "
                                 "calibration file (default: the built-in defaults)")
    scene: Optional[str] = Field(None, description="'standard' (default) or a scene file "
                                 "relative to the calibration file")
    set_: dict[str, Scalar] = Field(default_factory=dict, alias="set",
                                    description="overrides of the model for every observation "
                                                "and prediction")
    parameters: dict[str, PriorCfg] = Field(min_length=1)
    observations: list[ObservationCfg] = Field(min_length=1)
    fidelity: str = "analytic"
    walkers: Optional[int] = Field(None, ge=1, le=100_000,
                                   description="default: max(32, 4 x parameters)")
    steps: int = Field(3000, ge=10, le=10_000_000)
    burn: Optional[int] = Field(None, ge=0, description="default: steps // 4")
    thin: int = Field(1, ge=1, le=1_000_000)
    seed: int = Field(0, ge=0, le=2**63 - 1)
    move: Literal[MOVES] = Field(
        "de", description="de: differential evolution (80 %) and snooker (20 %) moves; "
                          "stretch: emcee's default affine-invariant move")
    convergence: ConvergenceCfg = ConvergenceCfg()
    predict: Optional[PredictCfg] = None

    @field_validator("fidelity")
    @classmethod
    def _fidelity(cls, v: str) -> str:
        """``fidelity`` is a tier name."""
        _check_fidelity(v)
        return v

    @model_validator(mode="after")
    def _check(self) -> "CalibrationConfig":
        """The rules between the keys (see the class docstring); raises :class:`Rule`."""
        floats = float_leaves()
        for key in self.parameters:
            ann = machine_leaf(key)
            if ann is None:
                raise Rule(f"parameters.{key}", None, unknown_key_rule(key, floats))
            if not _is_float(ann):
                raise Rule(f"parameters.{key}", None, "is not a continuous (float) key; a "
                           "calibration samples float keys only, e.g. " + ", ".join(floats[:4]))
        _check_set_keys("set", self.set_)
        for key in self.set_:
            if key in self.parameters:
                raise Rule(f"set.{key}", self.set_[key], "is a free parameter; the model "
                           "overrides cannot also fix it")
        for i, obs in enumerate(self.observations):
            for key in obs.set_:
                if key in self.parameters:
                    raise Rule(f"observations[{i}].set.{key}", obs.set_[key],
                               "is a free parameter; an observation cannot also fix it")
        if self.predict is not None:
            sets = [("predict.set", self.predict.set_), ("predict.axes", self.predict.axes)]
            sets += [(f"predict.points[{i}].set", p.set_) for i, p in enumerate(self.predict.points)]
            for where, overrides in sets:
                for key in overrides:
                    if key in self.parameters:
                        raise Rule(f"{where}.{key}", None, "is a free parameter; predictions "
                                   "draw it from the posterior")
        ndim = len(self.parameters)
        least = max(4, 2 * ndim)
        if self.walkers is not None and self.walkers < least:
            raise Rule("walkers", self.walkers, f"must be >= {least} (an ensemble sampler needs "
                       "at least twice as many walkers as parameters, and the moves need 4)")
        if self.burn is not None and self.burn >= self.steps:
            raise Rule("burn", self.burn, f"must be < steps = {self.steps}")
        return self

    @property
    def n_walkers(self) -> int:
        """Walkers, resolved (``walkers`` or max(32, 4 x parameters))."""
        return self.walkers if self.walkers is not None else max(32, 4 * len(self.parameters))

    @property
    def n_burn(self) -> int:
        """Burn-in steps, resolved (``burn`` or steps // 4)."""
        return self.burn if self.burn is not None else self.steps // 4


# --- loading (the file edge) ----------------------------------------------------------------

@dataclass(frozen=True)
class SceneRef:
    """A resolved scene reference: ``config`` None for the standard view, else the loaded
    scene; ``source`` names it in messages; ``base_dir`` is the scene file's folder
    (relative volume paths are read from there; None for the standard view); ``key``
    (SHA-256 hex of the scene and its folder) is equal only for equal geometry, so it
    keys the geometry cache of :mod:`dse.sweep.cache`."""
    config: Optional[SceneConfig]
    source: str
    base_dir: Optional[Path]
    key: str


def _scene_ref(config: Optional[SceneConfig], source: str, base_dir: Optional[Path]) -> SceneRef:
    """The :class:`SceneRef` of ``config`` read from ``source`` in ``base_dir``, with its key."""
    import hashlib
    import json
    payload = {"scene": dump(config) if config is not None else STANDARD_SCENE,
               "base_dir": str(base_dir) if base_dir is not None else None}
    key = hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()
    return SceneRef(config, source, base_dir, key)


@dataclass(frozen=True)
class CalibrationFile:
    """A calibration file with everything it names read: ``cfg`` the validated file,
    ``name`` its name (the file's stem by default), ``model_data`` the base model as
    plain data (empty: the built-in defaults) read from ``model_source``, and ``scenes``
    every scene it names, by the string written in the file."""
    cfg: CalibrationConfig
    source: str
    name: str
    model_data: dict
    model_source: str
    scenes: dict[str, SceneRef]   # as written in the file ('standard' or a path) -> scene

    def scene_for(self, written: Optional[str]) -> SceneRef:
        """The scene an observation or point uses (its own, else the file's, else standard)."""
        return self.scenes[written or self.cfg.scene or STANDARD_SCENE]


def _scene_strings(cfg: CalibrationConfig) -> list[tuple[str, str]]:
    """(key, scene as written) of every scene the file names, in file order."""
    out = [("scene", cfg.scene)] + [(f"observations[{i}].scene", o.scene)
                                    for i, o in enumerate(cfg.observations)]
    if cfg.predict is not None:
        out.append(("predict.scene", cfg.predict.scene))
        out += [(f"predict.points[{i}].scene", p.scene) for i, p in enumerate(cfg.predict.points)]
    return [(k, v) for k, v in out if v is not None]


def load_calibration(path: str | Path) -> CalibrationFile:
    """Read and validate the calibration file at ``path`` (a missing ``sweeps/...`` path
    is read from the shipped copy), its machine model and its scenes: a
    :class:`CalibrationFile`.  Raises InputError naming the file and key."""
    from ..io.shipped import shipped_path
    from .load import read_yaml_file
    return calibration_from_data(read_yaml_file(path), str(path), shipped_path(path))


def calibration_from_data(data: Any, source: str, path: str | Path) -> CalibrationFile:
    """Validate parsed calibration ``data`` (named ``source`` in messages) from the file at
    ``path``; read the model and scenes it names, relative to the file's folder.  The
    machine of each observation is checked when the problem is built
    (:mod:`dse.calibrate.problem`)."""
    from .load import load_scene, read_yaml_file
    path = Path(path)
    cfg = validate(CalibrationConfig, data, source)
    base = path.resolve().parent
    model_data: dict = {}
    model_source = "(built-in defaults)"
    if cfg.model is not None:
        mpath = Path(cfg.model)
        mpath = Path(os.path.normpath(mpath if mpath.is_absolute() else base / mpath))
        if not mpath.is_file():
            raise InputError("file not found (paths are relative to the calibration file)",
                             source=source, key="model", value=cfg.model)
        model_data = read_yaml_file(mpath)
        model_source = str(mpath)
        if not isinstance(model_data, dict):
            raise InputError("the top level must be a mapping of keys to values",
                             source=model_source, value=model_data)
    scenes = {STANDARD_SCENE: _scene_ref(None, "(standard view)", None)}
    for key, written in _scene_strings(cfg):
        if written in scenes:
            continue
        spath = Path(written)
        spath = Path(os.path.normpath(spath if spath.is_absolute() else base / spath))
        if not spath.is_file():
            raise InputError(f"file not found (paths are relative to the calibration file; "
                             f"'{STANDARD_SCENE}' is the built-in view)", source=source,
                             key=key, value=written)
        scenes[written] = _scene_ref(load_scene(spath), str(spath), spath.resolve().parent)
    name = cfg.name or path.name.removesuffix(".yaml").removesuffix(".yml")
    return CalibrationFile(cfg=cfg, source=source, name=name, model_data=model_data,
                           model_source=model_source, scenes=scenes)
