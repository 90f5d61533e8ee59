"""The environment: the clock and the schedule (SimPy's ``simpy.core``).

Every scheduled event has the key ``(time, priority, sequence number)`` and
events are processed in increasing key order, as in SimPy 4, so a model
gives the same timeline on both kernels.  Time is an int in the caller's
unit.  The schedule is a heap of ``(time, priority, seq, event)`` and two
FIFOs for the events scheduled at ``now`` with delay 0 and priority URGENT
or NORMAL; :func:`dse.sim.loop.run_events` processes it, and its module doc
states what it relies on.
"""

from __future__ import annotations

from collections import deque
from heapq import heappush
from operator import index as _as_index
from typing import Any, Generator, Iterable, Optional

from .events import (_NOCB, K_EVENT, K_TIMEOUT, NORMAL, PENDING, URGENT,
                     AllOf, AnyOf, Event, Process, Timeout, _Event, _initialize)
from .exceptions import EmptySchedule, StopSimulation
from .loop import run_events

__all__ = ["Environment", "Infinity"]

Infinity = float("inf")
"""What :meth:`Environment.peek` returns when nothing is scheduled."""

_new = object.__new__


def _check_delay(delay: Any, what: str = "delay") -> int:
    """Return *delay* (an int, an int subclass or a numpy integer) as an int
    >= 0; ValueError for anything else, floats and bools included, naming
    *what* was given."""
    if isinstance(delay, (bool, float)):
        # 5.0 is rejected too: accepting it would let fractional times creep
        # in through arithmetic elsewhere in a model.
        raise ValueError(f"{what} must be a non-negative int, got {delay!r} "
                         f"({type(delay).__name__}); time is an integer count "
                         f"of the model's unit (the machine model uses ps)")
    try:
        delay = _as_index(delay)  # int subclasses and numpy integers
    except TypeError:
        raise ValueError(f"{what} must be a non-negative int, got {delay!r} "
                         f"({type(delay).__name__})") from None
    if delay < 0:
        raise ValueError(f"Negative delay {delay}: {what} must be a non-negative "
                         f"int, got {delay}")
    return delay


class Environment:
    """The simulation clock and the schedule of pending events.

    ``Environment(initial_time=0)``: time is an int in the caller's unit,
    starting at *initial_time* (ValueError if it is not an int >= 0).
    ``now`` is the clock, a plain attribute that only the kernel may set
    (the event loop raises RuntimeError if something else did).  Models may
    set their own attributes on an environment.
    """

    __slots__ = ("now", "_queue", "_urgent", "_normal", "_seq", "_hot",
                 "_active_proc", "_processed", "__dict__")  # __dict__: models' own attributes

    def __init__(self, initial_time: int = 0) -> None:
        if initial_time.__class__ is not int:
            initial_time = _check_delay(initial_time, "initial_time")
        # The clock: a plain slot, read by models far more often than anything
        # else of the kernel (a property read costs about 10x more in CPython
        # 3.11).  Only the kernel writes it; the loop checks that nobody else did.
        self.now = initial_time
        self._queue: list = []
        self._urgent: deque = deque()
        self._normal: deque = deque()
        self._seq = 0  # sequence number of the last heap entry
        # True whenever the heap may hold an entry at time ``now`` (loop.py, H3).
        self._hot = False
        self._active_proc: Optional[Process] = None
        self._processed = 0

    @property
    def active_process(self) -> Optional[Process]:
        """The process whose generator is running, else None."""
        return self._active_proc

    @property
    def events_processed(self) -> int:
        """Number of events processed so far, by run() and step()."""
        return self._processed

    def process(self, generator: Generator) -> Process:
        """Start a :class:`Process` running *generator* now, before the
        NORMAL events already due now (its start is URGENT); return it.
        ValueError if *generator* is not a generator."""
        # Process.__init__ inlined (two calls fewer).
        try:
            send = generator.send
            generator.throw
        except AttributeError:
            raise ValueError(f"{generator!r} is not a generator") from None
        p = _new(Process)
        p.env = self
        p._cbs = _NOCB
        p._value = PENDING
        p._kind = K_EVENT
        p._generator = generator
        p._send = send
        p._target = _initialize(self, p)
        return p

    def timeout(self, delay: int = 0, value: Any = None) -> Timeout:
        """Return a :class:`Timeout` event, triggered with *value* and
        processed *delay* (an int >= 0, else ValueError) units from now."""
        ev = _Event()
        ev.env = self
        ev._cbs = _NOCB
        ev._value = value
        ev._ok = True
        ev._kind = K_TIMEOUT
        if delay.__class__ is int and delay > 0:
            self._seq = seq = self._seq + 1
            heappush(self._queue, (self.now + delay, NORMAL, seq, ev))
        else:
            self.schedule(ev, NORMAL, delay)  # validates the delay
        return ev

    def event(self) -> Event:
        """Return a new pending :class:`Event`, to be triggered with
        ``succeed()`` or ``fail()``; the same as ``Event(env)``, faster."""
        ev = _Event()
        ev.env = self
        ev._cbs = _NOCB
        ev._value = PENDING
        ev._kind = K_EVENT
        return ev

    def all_of(self, events: Iterable[Event]) -> AllOf:
        """Return an :class:`AllOf` condition: it succeeds once all *events*
        have succeeded, and fails as soon as one fails."""
        return AllOf(self, events)

    def any_of(self, events: Iterable[Event]) -> AnyOf:
        """Return an :class:`AnyOf` condition: it succeeds once one of
        *events* has succeeded, and fails as soon as one fails."""
        return AnyOf(self, events)

    def schedule(self, event: Event, priority: int = NORMAL, delay: int = 0) -> None:
        """Schedule *event* (already triggered) for processing at
        ``now + delay`` with *priority* (URGENT, NORMAL or any int: lower
        goes first at equal times).  ValueError unless *delay* is an int >= 0."""
        if delay.__class__ is not int or delay < 0:
            delay = _check_delay(delay)
        if delay == 0 and priority == NORMAL:
            self._normal.append(event)
        elif delay == 0 and priority == URGENT:
            self._urgent.append(event)
        else:
            if delay == 0:
                self._hot = True
            self._seq = seq = self._seq + 1
            heappush(self._queue, (self.now + delay, priority, seq, event))

    def peek(self) -> Any:
        """Return the time of the next scheduled event, or :data:`Infinity`
        if nothing is scheduled."""
        if self._urgent or self._normal:
            return self.now
        return self._queue[0][0] if self._queue else Infinity

    def step(self) -> None:
        """Process the next event, only that one; EmptySchedule if nothing
        is scheduled.  An undefused failure of the event is raised."""
        if not (self._urgent or self._normal or self._queue):
            raise EmptySchedule()
        run_events(self, once=True)

    def run(self, until: Any = None) -> Any:
        """Process events until none is left (return None), until time
        *until* (an int > now, else ValueError; the events at that time are
        left scheduled; return None), or until event *until* has been
        processed (return its value, or raise its exception).

        An undefused failure of any event is raised out of ``run()``;
        RuntimeError if the schedule runs out before event *until* is
        processed.
        """
        if until is not None:
            if not isinstance(until, Event):
                at = until if until.__class__ is int else _check_delay(until, "run(until=...)")
                if at <= self.now:
                    raise ValueError(f"until ({at}) must be greater than the current "
                                     f"simulation time: run(until={at}) must be "
                                     f"later than now={self.now}")
                until = self.event()
                until._ok = True
                until._value = None
                self._seq = seq = self._seq + 1
                heappush(self._queue, (at, URGENT, seq, until))
            elif until._cbs is None:
                return until.value
            until.callbacks.append(StopSimulation.callback)
        try:
            run_events(self)
        except StopSimulation as stop:
            return stop.args[0]
        if until is not None:
            raise RuntimeError(f'No scheduled events left but "until" event '
                               f'was not triggered: {until!r}')
        return None

