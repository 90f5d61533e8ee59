"""The interval gate and delay registers that give a unit the config's interval and
latency in clocks (``rtl.clock_ns``): ``lut.latency_ns`` / ``lut.pipeline_stages`` and
``vcp.node_latency_ns`` / ``vcp.node_pipeline_stages`` (docs/rtl.md, "Unit times in
clocks").

:class:`Paced` wraps a unit whose own interval and latency are at most the target's
(one clock a pass, its own register stages) and makes it the model's pipelined unit of
interval I, latency L and capacity C (docs/machine-model.md, "Pipelined units and
FIFOs"): a ray is taken at most every I clocks and only while fewer than C rays are
inside (the gate in front), and the unit's result passes through L - (the unit's own
latency) elastic one-clock delay registers behind it (a ray that reaches the last one
while the output is full waits there, the rays behind it keep moving up).
"""

from __future__ import annotations

from amaranth import Module, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from .counters import Activity

__all__ = ["Paced"]


class Paced(wiring.Component):
    """``unit`` (a component with stream ports ``i`` and ``o`` of layouts ``in_layout``,
    ``out_layout``, latency ``unit_latency`` clocks) as a unit of ``interval``,
    ``latency`` and ``capacity`` clocks / rays; ``name``: the unit's (its counters')."""

    def __init__(self, unit, in_layout, out_layout, interval: int, latency: int,
                 capacity: int, unit_latency: int, name: str) -> None:
        if latency < unit_latency or interval < 1:
            raise ValueError(f"{name}: latency {latency} below the unit's {unit_latency}")
        self.unit = unit
        self.interval, self.latency, self.capacity = interval, latency, capacity
        self.extra = latency - unit_latency
        self.name = name
        self.out_layout = out_layout
        super().__init__({"i": In(stream.Signature(in_layout)),
                          "o": Out(stream.Signature(out_layout))})
        self.act = Activity(*(Signal(name=f"{name}_{f}") for f in
                              ("busy", "starved", "blocked", "take", "leave")),
                            inside=Signal(range(capacity + 1), name=f"{name}_inside"),
                            latency=latency)

    def elaborate(self, platform):
        """The gate (clocks since the last take, rays inside), the unit, and the delay
        registers."""
        m = Module()
        u = self.unit
        m.submodules.unit = u
        I, C = self.interval, self.capacity
        since = Signal(range(I + 2), init=I + 1, name=f"{self.name}_since")
        inside = self.act.inside
        leave = self.o.valid & self.o.ready
        gate = (since >= I) & ((inside < C) | leave)
        m.d.comb += [u.i.valid.eq(self.i.valid & gate), self.i.ready.eq(u.i.ready & gate),
                     u.i.payload.eq(self.i.payload)]
        take = self.i.valid & self.i.ready
        with m.If(take):
            m.d.sync += since.eq(1)
        with m.Elif(since <= I):
            m.d.sync += since.eq(since + 1)
        m.d.sync += inside.eq(inside + take - leave)
        self._delay_line(m, u.o)
        act = self.act
        # Starved: out of its interval with a place free, so it would take a ray that came
        # (a ray taken in this clock arrives, in the model's time, at its end).
        m.d.comb += [act.busy.eq((since >= 1) & (since <= I)),
                     act.starved.eq((since > I) & (inside < C)),
                     act.blocked.eq(0), act.take.eq(take), act.leave.eq(leave)]
        return m

    def _delay_line(self, m, src) -> None:
        """``self.extra`` elastic registers from stream ``src`` to the output (a register
        loads when it is empty or its ray moves on)."""
        E = self.extra
        if E == 0:
            m.d.comb += [self.o.valid.eq(src.valid), self.o.payload.eq(src.payload),
                         src.ready.eq(self.o.ready)]
            return
        vs = [Signal(name=f"{self.name}_dv{k}") for k in range(E)]
        ds = [Signal(self.out_layout, name=f"{self.name}_dd{k}") for k in range(E)]
        readies = []
        nxt = self.o.ready
        for v in reversed(vs):
            nxt = ~v | nxt
            readies.append(nxt)
        readies = readies[::-1]
        m.d.comb += src.ready.eq(readies[0])
        prev_v, prev_d = src.valid, src.payload
        for v, d, r in zip(vs, ds, readies):
            with m.If(r):
                m.d.sync += [v.eq(prev_v), d.eq(prev_d)]
            prev_v, prev_d = v, d
        m.d.comb += [self.o.valid.eq(vs[-1]), self.o.payload.eq(ds[-1])]
