"""The calibration's Markdown summary and JSON documents (strings and dicts; no I/O).

:mod:`dse.io.calibration_out` writes them: ``summary.md`` (:func:`summary_markdown`),
``diagnostics.json``, ``predictive.json`` and the resolved config inside ``chain.npz``
and ``run.json``, all as :func:`dumps` text (sorted keys, non-finite numbers as null).
"""

from __future__ import annotations

import json
import math
from typing import Optional

from .. import __version__
from ..report.text import fmt_time
from .run import CalibrationOutcome

__all__ = ["summary_markdown", "diagnostics_doc", "predictive_doc", "config_doc",
           "refusal_message", "fmt_quantity"]


def fmt_quantity(value: Optional[float], quantity: str) -> str:
    """A value of a measured quantity with its unit (times scaled, rates in frames/s)."""
    if value is None or not math.isfinite(value):
        return "-"
    if quantity == "frames_per_s":
        return f"{value:.5g} frames/s"
    return fmt_time(value)


def config_doc(outcome: CalibrationOutcome) -> dict:
    """The resolved calibration: its config, the model it used and the seed."""
    cal = outcome.problem.cal
    return {"calibration": cal.cfg.model_dump(mode="json", by_alias=True),
            "source": cal.source, "name": cal.name, "model_source": cal.model_source,
            "model": cal.model_data, "walkers": cal.cfg.n_walkers, "burn": cal.cfg.n_burn,
            "seed": outcome.seed, "dse_version": __version__}


def diagnostics_doc(outcome: CalibrationOutcome) -> dict:
    """Convergence figures and the verdict (written whether or not it converged)."""
    cfg = outcome.problem.cal.cfg
    doc = outcome.convergence.as_dict(outcome.problem.keys)
    doc.update({"walkers": cfg.n_walkers, "steps": cfg.steps, "thin": cfg.thin,
                "seed": outcome.seed, "move": cfg.move, "fidelity": cfg.fidelity,
                "insensitive_parameters": list(outcome.problem.insensitive),
                "analytic_not_exact": [{"observation": o, "why": w}
                                       for o, w in outcome.problem.inexact]})
    return doc


def predictive_doc(outcome: CalibrationOutcome) -> dict:
    """Posterior-predictive bands of the observations and of the predicted configurations."""
    doc = {"observations": outcome.fit or []}
    pc = outcome.problem.cal.cfg.predict
    if pc is not None:
        doc["predict"] = {"quantity": pc.quantity, "unit": pc.unit,
                          "fidelity": pc.fidelity or outcome.problem.cal.cfg.fidelity,
                          "points": outcome.predictions or []}
    return doc


def refusal_message(outcome: CalibrationOutcome) -> str:
    """One paragraph: why the posterior is not reported and what to change."""
    probs = "; ".join(outcome.convergence.problems)
    return f"{outcome.problem.cal.source}: the chain has not converged, so no posterior is " \
           f"reported: {probs}"


def _interval(stats: dict, lo: str, hi: str) -> str:
    """``[lo, hi]`` of two quantiles of ``stats``, to five digits."""
    return f"[{stats[lo]:.5g}, {stats[hi]:.5g}]"


def _posterior_lines(outcome: CalibrationOutcome) -> list[str]:
    """The posterior table (median, 68 %, 95 % and 90 % intervals per parameter), with
    the parameters no observation depends on and where the analytic tier is not exact."""
    prob = outcome.problem
    lines = ["## Posterior", "",
             "| parameter | prior | median | 68 % interval | 95 % interval | 90 % interval |",
             "|---|---|---|---|---|---|"]
    for key, prior in zip(prob.keys, prob.priors):
        s = outcome.summary[key]
        lines.append(f"| `{key}` | {prior.describe()} | {s['median']:.5g} | "
                     f"{_interval(s, 'q16', 'q84')} | {_interval(s, 'q025', 'q975')} | "
                     f"{_interval(s, 'q05', 'q95')} |")
    if prob.insensitive:
        lines += ["", "No observation depends on " + ", ".join(f"`{k}`" for k in prob.insensitive)
                  + " (between its prior's 5 % and 95 % quantiles): its posterior is its prior."]
    if prob.inexact:
        lines += ["", "The analytic tier is not exact for "
                  + "; ".join(f"{o} ({w})" for o, w in prob.inexact)
                  + ": the calibrated values are effective values of the closed form "
                    "(an exact tier such as fidelity: event would not need that)."]
    return lines


def _convergence_lines(outcome: CalibrationOutcome) -> list[str]:
    """Autocorrelation time, kept steps per tau and effective samples per parameter, the
    acceptance fractions and the rule they were held to."""
    cfg, conv = outcome.problem.cal.cfg, outcome.convergence
    lines = ["## Convergence", "",
             "| parameter | tau (steps) | kept steps / tau | effective samples |", "|---|---|---|---|"]
    for key, t, e in zip(outcome.problem.keys, conv.tau, conv.ess):
        lines.append(f"| `{key}` | {t:.1f} | {conv.kept_steps / t:.0f} | {e:,.0f} |")
    return lines + ["", f"Mean acceptance fraction {conv.acceptance_mean:.3f} (walkers "
                    f"{conv.acceptance_min:.3f} ... {conv.acceptance_max:.3f}); rule: at least "
                    f"{cfg.convergence.tau_multiple:g} tau after burn-in, acceptance in "
                    f"[{cfg.convergence.acceptance_min:g}, {cfg.convergence.acceptance_max:g}]."]


def _fit_lines(outcome: CalibrationOutcome) -> list[str]:
    """Each observation beside its posterior median and 90 % band, with z."""
    def line(row: dict) -> str:
        q = row["quantity"]
        unit = f" ({row['unit']})" if row.get("unit") else ""
        return (f"| {row['label']}{unit} | {fmt_quantity(row['observed'], q)} | "
                f"{fmt_quantity(row['sigma'], q)} | {fmt_quantity(row.get('median'), q)} | "
                f"{fmt_quantity(row.get('q05'), q)} ... {fmt_quantity(row.get('q95'), q)} | "
                f"{row.get('z', float('nan')):+.2f} |")
    return ["## Observations against the posterior", "",
            "| observation | observed | sigma | posterior median | 90 % band | z |",
            "|---|---|---|---|---|---|"] + [line(row) for row in outcome.fit or []]


def _prediction_lines(outcome: CalibrationOutcome) -> list[str]:
    """The predicted configurations' bands, beside their published values."""
    cfg = outcome.problem.cal.cfg
    pc = cfg.predict
    what = pc.quantity + (f" of {pc.unit}" if pc.unit else "")
    lines = [f"## Predictions ({what}, {pc.fidelity or cfg.fidelity} tier)", "",
             "The bands are credible intervals of the model's quantity, from "
             f"{outcome.predictions[0]['draws']} posterior draws.", "",
             "| configuration | median | 68 % band | 95 % band | published | inside 90 % |",
             "|---|---|---|---|---|---|"]
    q = pc.quantity
    for row in outcome.predictions:
        pub = row.get("published")
        inside = "-" if pub is None else ("yes" if row.get("published_in_90") else "no")
        lines.append(f"| {row['label']} | {fmt_quantity(row.get('median'), q)} | "
                     f"{fmt_quantity(row.get('q16'), q)} ... {fmt_quantity(row.get('q84'), q)} | "
                     f"{fmt_quantity(row.get('q025'), q)} ... "
                     f"{fmt_quantity(row.get('q975'), q)} | {fmt_quantity(pub, q)} | {inside} |")
    return lines


def summary_markdown(outcome: CalibrationOutcome, figures: list[str]) -> str:
    """summary.md of a converged run: the file, tier and sampler, then the posterior,
    convergence, observations and (with ``predict``) predictions sections, and links to
    ``figures`` (file names beside summary.md)."""
    cal = outcome.problem.cal
    cfg = cal.cfg
    conv = outcome.convergence
    n = (conv.kept_steps + cfg.thin - 1) // cfg.thin * cfg.n_walkers
    lines = [f"# Calibration: {cal.name}", ""]
    if cfg.description:
        lines += [cfg.description.strip(), ""]
    lines += [f"- file: `{cal.source}`; model: `{cal.model_source}`",
              f"- fidelity inside the likelihood: {cfg.fidelity}; "
              f"{len(outcome.problem.likelihood.observations)} observation(s)",
              f"- sampler: emcee, move {cfg.move}, {cfg.n_walkers} walkers x {cfg.steps} steps, "
              f"burn-in {cfg.n_burn}, thin {cfg.thin}, seed {outcome.seed}; {n:,} posterior "
              f"samples", ""]
    lines += _posterior_lines(outcome) + [""] + _convergence_lines(outcome) + [""] + \
        _fit_lines(outcome)
    if outcome.predictions:
        lines += [""] + _prediction_lines(outcome)
    if figures:
        lines += ["", "## Figures", ""] + [f"![{f}]({f})" for f in figures]
    return "\n".join(lines) + "\n"


def dumps(doc) -> str:
    """``doc`` as stable JSON text: indented, sorted keys, NaN and infinities as null, one
    newline at the end."""
    return json.dumps(_clean(doc), indent=1, sort_keys=True, allow_nan=False) + "\n"


def _clean(v):
    """``v`` with every non-finite float replaced by None, recursively."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    return v
