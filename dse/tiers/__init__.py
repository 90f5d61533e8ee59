"""Timing tiers behind one entry point, :func:`run_tier`, cross-checked against the event
model.

``event`` (:mod:`.event`, the discrete-event model on every ray: the reference),
``analytic`` (:mod:`.analytic`, the closed form), ``vector`` (:mod:`.vector`, the event
model's exact recurrences, compiled), ``sampled`` (:mod:`.sampled`, the event model on a
sample of the rays, with a confidence interval) and ``auto`` (:mod:`.choose`, the
cheapest tier exact for the machine).  Every tier returns a :class:`.result.TimingResult`.
docs/tiers.md states what each assumes and its measured error.
"""

from .dispatch import FIDELITIES, TIERS, run_tier
from .result import TimingResult, UnitStats

__all__ = ["run_tier", "TIERS", "FIDELITIES", "TimingResult", "UnitStats"]
