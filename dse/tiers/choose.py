"""The ``auto`` tier: the cheapest tier that is exact for the configuration.

Costs, cheapest first: analytic (microseconds, from the ray counts), vector
(milliseconds, one compiled pass over the rays), sampled (the event model on
a few per cent of the rays), event (the event model on every ray).  Every
service time in the model is deterministic, so the vector tier is exact for
every configuration and the analytic tier is exact inside the domain that
``analytic_exact`` checks.  When the tiers the caller allows include no exact
one, the most accurate allowed tier runs (sampled, with a confidence
interval, before analytic); the result says which tier ran and why.
"""

from __future__ import annotations

from ..machine.timing import MachineTiming
from .analytic import CycleStats, analytic_exact
from .dispatch import TIERS

__all__ = ["choose_tier"]

#: Tiers by accuracy when none allowed is exact: most accurate first.
_INEXACT_PREFERENCE = ("event", "vector", "sampled", "analytic")


def choose_tier(timing: MachineTiming, pixels: int, dispatched: int,
                allowed: tuple[str, ...] = TIERS,
                cycles: CycleStats | None = None) -> tuple[str, str]:
    """(tier, why) for ``auto``: the cheapest tier among ``allowed`` that is exact for
    ``timing`` on a frame of ``pixels`` tested and ``dispatched`` rays, else the most
    accurate one allowed; ``cycles``: the stream's per-ray PVM cycles when it carries
    them (:func:`dse.tiers.analytic.cycle_stats`).  ``why`` is one sentence for the
    result."""
    exact_an, why_an = analytic_exact(timing, pixels, dispatched, cycles)
    exact = {"analytic": exact_an, "vector": True, "sampled": False, "event": True}
    for tier in TIERS:
        if tier in allowed and exact[tier]:
            if tier == "analytic":
                return tier, "auto: analytic, the cheapest tier, is exact here"
            if tier == "vector":
                reason = (f"analytic is not exact ({why_an})" if "analytic" in allowed
                          else "analytic is not allowed")
                return tier, f"auto: vector, the cheapest exact tier allowed ({reason})"
            return tier, "auto: event, the only exact tier allowed"
    for tier in _INEXACT_PREFERENCE:
        if tier in allowed:
            return tier, (f"auto: no allowed tier is exact ({why_an}); {tier} is the most "
                          "accurate one allowed")
    raise ValueError("no tier allowed")
