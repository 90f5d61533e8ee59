"""What every machine unit shares: a name, its timing, and its busy/blocked times.

Each unit is a component with the same small contract: ``build`` (constructor),
``connect(inp, out)`` (its FIFOs), ``run()`` (a kernel process generator), and
the counters below, which :func:`dse.tiers.event.collect` reads after the run.
"""

from __future__ import annotations

from .timing import UnitTiming

__all__ = ["Unit", "PlacedUnit"]


class Unit:
    """Base of the units on the ray pipeline."""

    name = "unit"

    def __init__(self, env, timing: UnitTiming) -> None:
        self.env = env
        self.timing = timing
        self.inp = None
        self.out = None
        self.busy_ps = 0       # time spent serving rays
        self.blocked_ps = 0    # time a finished ray waited for room downstream
        self.rays = 0
        self.first_in_ps = None
        self.last_out_ps = 0

    def connect(self, inp, out) -> None:
        """Attach the input and output FIFOs (None at the pipeline's ends)."""
        self.inp = inp
        self.out = out

    def _check_connected(self, need_in: bool, need_out: bool) -> None:
        if need_in and self.inp is None:
            raise RuntimeError(f"unit {self.name!r} has no input FIFO (connect it first)")
        if need_out and self.out is None:
            raise RuntimeError(f"unit {self.name!r} has no output FIFO (connect it first)")

    def _stored(self, t0: int) -> None:
        """Book-keeping once a ray is in the next FIFO (it was ready at ``t0``)."""
        out = self.out
        now = self.env.now
        self.blocked_ps += now - t0
        out.put_sum += now
        self.last_out_ps = now
        n = len(out.store.items)
        if n > out.max_len:
            out.max_len = n


class PlacedUnit(Unit):
    """A unit with ``timing.capacity`` places: a ray holds one from being taken until it is
    in the next FIFO; the unit waits on ``_room`` while all are held."""

    def __init__(self, env, timing: UnitTiming) -> None:
        super().__init__(env, timing)
        self.inside = 0          # rays taken and not yet in the output FIFO
        self._room = None        # event the unit waits on while all places are taken

    def _left(self, t0: int) -> None:
        """The ray is in the next FIFO: book it and free its place."""
        self._stored(t0)
        self.inside -= 1
        room = self._room
        if room is not None:
            self._room = None
            room.succeed()
