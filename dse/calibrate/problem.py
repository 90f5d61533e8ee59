"""From a loaded calibration file to the problem the sampler solves.

Everything a run could trip over is checked here, before any sampling: each
observation's and prediction's overrides make a valid machine, every scene
fits its machine, the priors' bounds are valid values of their keys, and each
observation has a finite prediction at the reference parameters (the prior
medians).  Errors name the calibration file and the key path inside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

from ..config.calibration import CalibrationFile
from ..config.load import machine_from_dict
from ..errors import InputError
from ..sweep import cache
from .forward import Forward, Point
from .likelihood import GaussianLikelihood, LogPosterior, Observation
from .priors import Prior, prior_from_cfg

__all__ = ["Problem", "build_problem", "build_points"]


@dataclass(frozen=True)
class Problem:
    """The calibration, ready to sample: priors, likelihood, posterior and predictions."""
    cal: CalibrationFile
    keys: tuple[str, ...]
    priors: tuple[Prior, ...]
    reference: tuple[float, ...]          # prior medians (the keys' own units)
    forward: Forward
    likelihood: GaussianLikelihood
    posterior: LogPosterior
    predict_points: tuple[Point, ...]
    predict_forward: Optional[Forward]
    published: tuple[Optional[float], ...]
    insensitive: tuple[str, ...]          # parameters no observation depends on
    inexact: tuple[tuple[str, str], ...] = ()   # (observation, why) where analytic is not exact


def _machine(cal: CalibrationFile, where: str, overrides: dict, keys, values):
    """The model with the file's and a point's overrides and the parameters set.

    Errors point into the calibration file (``observations[2].set.screen.width``).
    """
    common = cal.cfg.set_
    pairs = list({**common, **overrides}.items()) + list(zip(keys, values))
    try:
        return machine_from_dict(cal.model_data, cal.model_source, pairs)
    except InputError as exc:
        for prefix, given in ((where, overrides), ("set", common)):
            for key in given:
                if exc.key and (exc.key == key or exc.key.startswith(key + ".")):
                    raise InputError(exc.rule, source=cal.source, key=f"{prefix}.{exc.key}",
                                     value=given[key], fix=exc.fix) from None
        for key, value in zip(keys, values):
            if exc.key == key:
                raise InputError(f"the prior median {value:g} is not a valid value: {exc.rule}",
                                 source=cal.source, key=f"parameters.{key}", fix=exc.fix) from None
        raise InputError(f"{exc.rule} (in the model with {where}'s overrides)",
                         source=exc.source, key=exc.key, value=exc.value, fix=exc.fix) from None


def build_points(cal: CalibrationFile, specs: list[dict[str, Any]], keys,
                 reference) -> list[Point]:
    """One :class:`Point` per spec (a dict of ``where``, ``label``, ``set``, ``scene``,
    ``quantity``, ``unit``): its machine is the model with the file's and the spec's
    overrides and the parameters ``keys`` at ``reference``; equal machines are one
    object (so :meth:`Forward.predict_many` prepares each once).  The ray counts come
    from :func:`dse.sweep.cache.counts` (once per scene, screen, culling and n).  A bad
    machine or scene raises InputError at ``where``."""
    machines: dict[str, object] = {}   # equal machines become one object: see predict_many
    out = []
    for spec in specs:
        cfg = _machine(cal, spec["where"] + ".set", spec["set"], keys, reference)
        cfg = machines.setdefault(cfg.model_dump_json(), cfg)
        ref = cal.scene_for(spec["scene"])
        try:
            pixels, dispatched = cache.counts(ref, cfg)
        except InputError as exc:
            raise InputError(f"{exc.rule} (used by {spec['where']})", source=exc.source,
                             key=exc.key, value=exc.value, fix=exc.fix) from None
        out.append(Point(label=spec["label"], where=spec["where"], config=cfg, scene=ref,
                         quantity=spec["quantity"], unit=spec["unit"], pixels=pixels,
                         dispatched=dispatched))
    return out


def _set_text(overrides: dict) -> str:
    """Overrides as ``key=value, ...`` (a point's default label)."""
    return ", ".join(f"{k}={v}" for k, v in overrides.items()) or "(base model)"


def _check_bounds(cal: CalibrationFile, keys, priors, reference, first_set: dict) -> None:
    """Each finite prior bound must be a valid value of its key (open bounds allowed)."""
    for i, (key, prior) in enumerate(zip(keys, priors)):
        for side, bound in (("low", prior.low), ("high", prior.high)):
            if bound is None:
                continue
            other = prior.high if side == "low" else prior.low
            inward = math.nextafter(bound, other if other is not None else
                                    (math.inf if side == "low" else -math.inf))
            errors = []
            for candidate in (bound, inward):
                values = list(reference)
                values[i] = candidate
                try:
                    machine_from_dict(cal.model_data, cal.model_source,
                                      list({**cal.cfg.set_, **first_set}.items())
                                      + list(zip(keys, values)))
                    errors = []
                    break
                except InputError as exc:
                    if exc.key != key:   # not the bound's fault (build_points checked the rest)
                        raise
                    errors.append(exc.rule)
            if errors:
                raise InputError(f"is not a valid value of {key}: {errors[-1]}",
                                 source=cal.source, key=f"parameters.{key}.{side}", value=bound,
                                 fix="keep the prior inside the key's valid range")


def build_problem(cal: CalibrationFile, evaluate: bool = True) -> Problem:
    """Check and assemble the calibration problem of ``cal`` (no sampling yet): a
    :class:`Problem`, or an InputError naming the calibration file and key.

    ``evaluate``: also run the model once per observation at the prior medians
    (checks the predictions are usable, and finds the parameters no observation
    depends on; ``dse validate`` skips it, since with the event tier it takes seconds).
    """
    cfg = cal.cfg
    keys = tuple(cfg.parameters)
    priors = tuple(prior_from_cfg(p) for p in cfg.parameters.values())
    reference = tuple(p.median for p in priors)
    specs = [{"where": f"observations[{i}]", "label": o.label or f"obs {i}: {_set_text(o.set_)}",
              "set": o.set_, "scene": o.scene, "quantity": o.quantity, "unit": o.unit}
             for i, o in enumerate(cfg.observations)]
    points = build_points(cal, specs, keys, reference)
    _check_bounds(cal, keys, priors, reference, cfg.observations[0].set_)
    forward = Forward(keys, cfg.fidelity)
    observations = []
    for p, o in zip(points, cfg.observations):
        if p.dispatched == 0 and p.quantity != "unit_time_s":
            raise InputError("its configuration dispatches no rays, so its frame time does not "
                             "depend on any parameter", source=cal.source, key=p.where,
                             fix="check the scene and the screen size")
        observations.append(Observation(point=p, value=o.value, sigma=o.sigma))
    likelihood = GaussianLikelihood(forward, observations)
    posterior = LogPosterior(priors, likelihood)
    insensitive: tuple[str, ...] = ()
    if evaluate:
        at_ref = likelihood.predictions(reference)
        for obs, f in zip(observations, at_ref or []):
            if not (math.isfinite(f) and f > 0):
                raise InputError(f"the model predicts {f!r} at the prior medians, which cannot "
                                 "be compared with a measurement", source=cal.source,
                                 key=obs.point.where)
        insensitive = _insensitive(likelihood, keys, priors, reference)
    pred_points: tuple[Point, ...] = ()
    published: tuple[Optional[float], ...] = ()
    pred_forward = None
    if cfg.predict is not None:
        pc = cfg.predict
        pspecs = []
        for i, overrides in enumerate(pc.grid()):
            pspecs.append({"where": f"predict.axes[{i}]", "label": _set_text(overrides),
                           "set": overrides, "scene": pc.scene, "quantity": pc.quantity,
                           "unit": pc.unit, "published": None})
        for i, pt in enumerate(pc.points):
            pspecs.append({"where": f"predict.points[{i}]",
                           "label": pt.label or _set_text({**pc.set_, **pt.set_}),
                           "set": {**pc.set_, **pt.set_}, "scene": pt.scene or pc.scene,
                           "quantity": pc.quantity, "unit": pc.unit, "published": pt.published})
        pred_points = tuple(build_points(cal, pspecs, keys, reference))
        published = tuple(s["published"] for s in pspecs)
        pred_forward = Forward(keys, pc.fidelity or cfg.fidelity)
    return Problem(cal=cal, keys=keys, priors=priors, reference=reference, forward=forward,
                   likelihood=likelihood, posterior=posterior, predict_points=pred_points,
                   predict_forward=pred_forward, published=published, insensitive=insensitive,
                   inexact=_inexact(cfg.fidelity, points))


def _inexact(fidelity: str, points) -> tuple[tuple[str, str], ...]:
    """Observations for which the analytic tier is not exact (at the prior medians)."""
    if fidelity != "analytic":
        return ()
    from ..machine.timing import machine_timing
    from ..tiers.analytic import analytic_exact
    out = []
    for p in points:
        if p.quantity == "unit_time_s":
            continue
        exact, why = analytic_exact(machine_timing(p.config), p.pixels, p.dispatched)
        if not exact:
            out.append((p.label, why))
    return tuple(out)


def _insensitive(likelihood: GaussianLikelihood, keys, priors, reference) -> tuple[str, ...]:
    """Parameters whose prior 5 % and 95 % quantiles give the same prediction everywhere."""
    import numpy as np
    base = likelihood.predictions(reference)
    out = []
    for i, (key, prior) in enumerate(zip(keys, priors)):
        moved = []
        for p in (0.05, 0.95):
            values = list(reference)
            values[i] = prior.from_u(float(prior.ppf_u(np.array([p]))[0]))
            moved.append(likelihood.predictions(values))
        if base is not None and all(m is not None and m == base for m in moved):
            out.append(key)
    return tuple(out)
