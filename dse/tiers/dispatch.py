"""One entry point for every timing tier: :func:`run_tier`.

The tier names are defined here and nowhere else.  Each tier adapts the machine's
timing to the stream (:func:`dse.machine.raycost.for_stream`: the span set-ups the stream
really has, the passes its rays make), so every tier charges a ray alike; ``auto``
adapts it once to choose the tier and hands the adapted timing on, which the tier then
takes as it is.
"""

from __future__ import annotations

from ..errors import InputError
from ..machine.raycost import for_stream
from ..machine.raystream import RayStream
from ..machine.timing import MachineTiming
from .result import TimingResult

__all__ = ["TIERS", "FIDELITIES", "run_tier", "check_fidelity", "check_allow"]

#: The tiers, cheapest first (the order ``auto`` tries them in).
TIERS = ("analytic", "vector", "sampled", "event")
#: What ``fidelity`` takes: the event model (the reference, the default) first, then the
#: cheaper tiers, then ``auto``, the cheapest tier that is exact for the machine.
FIDELITIES = ("event", "analytic", "vector", "sampled", "auto")


def check_fidelity(fidelity: str, source: str = "--fidelity", key: str = "") -> str:
    """``fidelity`` when it is one of FIDELITIES; otherwise an InputError naming them, at
    ``key`` of ``source`` (a file's key, or a command-line option with no key)."""
    if fidelity not in FIDELITIES:
        raise InputError(f"must be one of {', '.join(FIDELITIES)}", source=source, key=key,
                         value=fidelity)
    return fidelity


def check_allow(allow: tuple[str, ...] | None, source: str = "--allow"
                ) -> tuple[str, ...] | None:
    """The tiers ``auto`` may choose among, checked: None (all of TIERS) or a non-empty
    tuple of tier names; otherwise an InputError naming the tiers."""
    if allow is None:
        return None
    allow = tuple(allow)
    if not allow or any(t not in TIERS for t in allow):
        raise InputError(f"must list one or more of {', '.join(TIERS)}", source=source,
                         value=",".join(allow))
    return allow


def run_tier(fidelity: str, timing: MachineTiming, stream: RayStream, *, kernel=None,
             allow: tuple[str, ...] | None = None, seed: int = 0) -> TimingResult:
    """The frame timing of one machine on one ray stream by the tier ``fidelity``.

    ``timing`` is the machine's (:func:`dse.machine.timing.machine_timing`), ``stream``
    the frame's rays (:func:`dse.machine.dispatch.ray_stream`).  ``auto`` picks the
    cheapest tier among ``allow`` (default: all of TIERS) that is exact for the machine
    and says why in ``TimingResult.why``.  ``kernel`` is the event kernel of the event
    and sampled tiers (default :mod:`dse.sim`; SimPy itself works too); ``seed`` drives
    the sampled tier's draw.  No file is read.  Raises InputError for an unknown tier
    name, ValueError for a stream that lacks the per-ray memory costs the machine needs.
    """
    check_fidelity(fidelity)
    allow = check_allow(allow)
    if timing.per_ray_pvm and stream.pvm_cycles is None and stream.pvm_ps is None \
            and fidelity != "analytic":
        raise ValueError("a skewed memory's or page-mode DRAM's rays cost different memory "
                         "times: build the stream with dse.machine.dispatch.ray_stream (it "
                         "carries RayStream.pvm_cycles or RayStream.pvm_ps)")
    if fidelity != "auto":
        return _run(fidelity, timing, stream, kernel, seed)
    from dataclasses import replace

    timing = for_stream(timing, stream)
    from .analytic import cycle_stats
    from .choose import choose_tier
    tier, why = choose_tier(timing, stream.pixels, stream.dispatched, allow or TIERS,
                            cycle_stats(stream))
    result = _run(tier, timing, stream, kernel, seed)
    return replace(result, why=f"{why}; {result.why}" if result.why else why,
                   extra={**result.extra, "requested_fidelity": "auto"})


def _run(tier: str, timing: MachineTiming, stream: RayStream, kernel, seed: int
         ) -> TimingResult:
    """One named tier of TIERS."""
    if tier == "analytic":
        from .analytic import simulate_analytic
        return simulate_analytic(timing, stream)
    if tier == "vector":
        from .vector import simulate_vector
        return simulate_vector(timing, stream)
    if tier == "sampled":
        import numpy as np

        from .sampled import simulate_sampled
        return simulate_sampled(timing, stream, np.random.default_rng(seed), kernel=kernel)
    from .event import simulate_event
    return simulate_event(timing, stream, kernel=kernel)
