"""The units' hardware counters, with the event model's meanings (docs/machine-model.md,
"Statistics"; docs/rtl.md, "Counters").

Each unit drives an :class:`Activity`: per clock, whether it is ``busy`` (serving a ray
for its interval), ``blocked`` (a finished ray waits for room downstream), ``starved``
(past its interval with a place free: it waits for a ray), and whether it takes
(``take``) or hands on (``leave``) a ray.  :func:`count` builds the counters over the frame's clocks (``run``):
busy, starved and blocked clocks, rays in and out, and the starved clocks between the
unit's first and its latest take (``starved_active``, for the bottleneck the counters
show).  A pipelined unit's blocked time is, as in the model, the sum over its rays of
the time each waited past its latency: the clocks its rays spent inside
(``inside_sum``) less latency x rays out.  :func:`fifo_level` follows a FIFO's
occupancy from its handshakes and keeps its largest.
"""

from __future__ import annotations

from dataclasses import dataclass

from amaranth import Mux, Signal

__all__ = ["Activity", "activity", "count", "fifo_level", "COUNTER_BITS", "UNIT_FIELDS"]

COUNTER_BITS = 32
#: The counters of a unit, in the order the top module's read port numbers them.
UNIT_FIELDS = ("busy", "starved", "blocked", "rays_in", "rays_out", "starved_active")


@dataclass(frozen=True)
class Activity:
    """A unit's per-clock state for its counters (1-bit signals; ``inside``: the rays
    inside a pipelined unit, or None when ``blocked`` is its blocked clock itself)."""
    busy: object
    starved: object
    blocked: object
    take: object
    leave: object
    inside: object = None
    latency: int = 0


def activity(name: str) -> Activity:
    """Fresh 1-bit signals of an :class:`Activity` named after unit ``name``."""
    return Activity(*(Signal(name=f"{name}_{f}") for f in
                      ("busy", "starved", "blocked", "take", "leave")))


def count(m, run, act: Activity, name: str, clear=None) -> dict:
    """The counters of :data:`UNIT_FIELDS` for ``act`` over the clocks with ``run`` high,
    set to 0 by ``clear``: {field: value} (values are signals or expressions of them)."""
    W = COUNTER_BITS
    ctr = {f: Signal(W, name=f"{name}_n_{f}") for f in
           ("busy", "starved", "blocked", "rays_in", "rays_out")}
    for f, cond in (("busy", act.busy), ("starved", act.starved), ("rays_in", act.take),
                    ("rays_out", act.leave)):
        with m.If(run & cond):
            m.d.sync += ctr[f].eq(ctr[f] + 1)
    out = dict(ctr)
    if act.inside is None:
        with m.If(run & act.blocked):
            m.d.sync += ctr["blocked"].eq(ctr["blocked"] + 1)
    else:
        with m.If(run):
            m.d.sync += ctr["blocked"].eq(ctr["blocked"] + act.inside)
        out["blocked"] = (ctr["blocked"] - act.latency * ctr["rays_out"])[:W]
    # Starved clocks from the first take to the latest (this clock's included).
    seen = Signal(name=f"{name}_seen")
    s_first = Signal(W, name=f"{name}_s_first")
    s_last = Signal(W, name=f"{name}_s_last")
    now = ctr["starved"] + (run & act.starved)
    with m.If(run & act.take):
        m.d.sync += [s_last.eq(now), seen.eq(1)]
        with m.If(~seen):
            m.d.sync += s_first.eq(now)
    out["starved_active"] = (s_last - s_first)[:W]
    if clear is not None:
        with m.If(clear):
            m.d.sync += [c.eq(0) for c in ctr.values()] + [seen.eq(0), s_first.eq(0),
                                                          s_last.eq(0)]
    return out


def fifo_level(m, fifo, name: str, clear=None):
    """The largest occupancy of ``fifo`` (a FIFO with stream ports ``i`` and ``o``),
    followed from its handshakes: +1 for a ray in, -1 for a ray out (a ray passed through
    an empty FIFO in one clock never occupies it); ``clear`` sets the largest to 0."""
    D = fifo.depth
    level = Signal(range(D + 1), name=f"{name}_level")
    top = Signal(range(D + 1), name=f"{name}_max")
    wr = fifo.i.valid & fifo.i.ready
    rd = fifo.o.valid & fifo.o.ready
    nxt = Mux(wr & ~rd, level + 1, Mux(rd & ~wr, level - 1, level))
    m.d.sync += level.eq(nxt)
    with m.If(nxt > top):
        m.d.sync += top.eq(nxt)
    if clear is not None:
        with m.If(clear):
            m.d.sync += top.eq(0)
    return top
