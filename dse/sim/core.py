"""Environment, events and processes of the discrete-event kernel.

The semantics are SimPy 4's for the subset implemented here: every scheduled
event has the key ``(time, priority, sequence number)`` and events are
processed in increasing key order, so a model gives the same timeline on both
kernels.  Time is an int in the caller's unit.  docs/event-kernel.md explains
the speed-ups and why each keeps SimPy's order:

* events scheduled at ``now`` with delay 0 and priority URGENT or NORMAL go
  to one of two FIFOs instead of the heap;
* the event loop resumes a waiting process inline, and processes an event
  that the process yields and that is certainly the next one at once (the
  fast path, see :meth:`Environment._loop`);
* one waiting process is kept in the event itself instead of in a callback
  list; the trigger of a store/resource request and the value builder of a
  condition (SimPy's first callbacks) are run by the loop from the event's
  kind;
* every event the kernel makes is an instance of one class, ``_Event``:
  CPython 3.11 specialises attribute access per type, so an event loop that
  sees five event classes runs its attribute accesses unspecialised, about
  15% slower overall.  ``Timeout``, ``StorePut`` etc. are therefore *kinds*
  (``isinstance`` works through a metaclass), not separate classes.
"""

from __future__ import annotations

from collections import deque
from heapq import heappop, heappush
from operator import index as _as_index
from typing import Any, Generator, Iterable, Optional

__all__ = [
    "Environment", "Event", "Timeout", "Initialize", "Process", "Condition",
    "ConditionValue", "AllOf", "AnyOf", "Interrupt", "EmptySchedule",
    "StopSimulation", "PENDING", "URGENT", "NORMAL", "Infinity",
]

PENDING: Any = object()
"""Sentinel value of an event that has not been triggered yet."""
URGENT = 0
"""Priority of process start-ups, interrupts and ``run(until=t)`` stops."""
NORMAL = 1
"""Priority of everything else: timeouts, succeed/fail, process ends."""
Infinity = float("inf")
"""What :meth:`Environment.peek` returns when nothing is scheduled."""

# ``Event._cbs`` holds the callbacks compactly: _NOCB (none yet), a Process
# (the single waiter, by far the common case: no list to build, append to or
# iterate), another single callable (a Condition waiting on the event, a
# carrier's function), a list of callables, or None once processed.
_NOCB: Any = ()

# Event kinds (``Event._kind``).  Odd kinds >= 3 are put-like requests: when
# processed, ``resource._trigger_get()`` is due if ``resource.get_queue`` is
# non-empty; even kinds >= 4 are get-like: ``resource._trigger_put()`` if
# ``resource.put_queue`` is non-empty.  SimPy keeps that trigger as the
# request's first callback; running it first is the same order.  K_COND: a
# Condition, whose value is built first when it is processed (SimPy's
# ``_build_value``, its first callback).
K_EVENT, K_TIMEOUT, K_INIT, K_PUT, K_GET, K_REQUEST, K_RELEASE, K_COND = range(8)
_KIND_NAMES = ("Event", "Timeout", "Initialize", "StorePut", "StoreGet",
               "Request", "Release", "Condition")


class EmptySchedule(Exception):
    """Raised by :meth:`Environment.step` when no event is scheduled."""


class StopSimulation(Exception):
    """Raised inside the event loop to end :meth:`Environment.run`."""

    @classmethod
    def callback(cls, event: "Event") -> None:
        """Callback put on the *until* event of :meth:`Environment.run`."""
        if event._ok:
            raise cls(event._value)
        raise event._value


class Interrupt(Exception):
    """Thrown into a process by :meth:`Process.interrupt`."""

    def __init__(self, cause: Any = None) -> None:
        super().__init__(cause)

    def __str__(self) -> str:
        return f"{self.__class__.__name__}({self.cause!r})"  # as SimPy

    @property
    def cause(self) -> Any:
        """The value given to :meth:`Process.interrupt`."""
        return self.args[0]


def _check_delay(delay: Any, what: str = "delay") -> int:
    """Return *delay* as an int, or raise ValueError: time is integral."""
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


class Event:
    """An event that may happen at some point in simulated time.

    It is *pending* until :meth:`succeed` or :meth:`fail` triggers it, which
    schedules it for processing; when processed, its :attr:`callbacks` are
    called with the event and set to ``None``.  Store and resource requests
    are events too (``resource``, ``item`` and ``usage_since`` are theirs);
    they can be cancelled, and used in ``with`` (a Request is released then).
    """

    # ``__dict__`` lets models set their own attributes, as on SimPy's
    # events; the kernel's fields stay slots.  ``proc`` is the process that
    # made a store/resource request (SimPy's ``Put.proc``/``Get.proc``).
    __slots__ = ("env", "_cbs", "_value", "_ok", "_defused", "_kind",
                 "resource", "item", "usage_since", "proc", "__dict__")

    def __init__(self, env: "Environment") -> None:
        self.env = env
        self._cbs = _NOCB
        self._value = PENDING
        self._kind = K_EVENT

    def __repr__(self) -> str:
        return f"<{_KIND_NAMES[self._kind]}() object at {id(self):#x}>"

    @property
    def callbacks(self) -> Optional[list]:
        """Callables to call with the event when processed; None afterwards."""
        cbs = self._cbs
        if cbs is None or cbs.__class__ is list:
            return cbs
        cbs = [] if cbs is _NOCB else [cbs]
        self._cbs = cbs
        return cbs

    @callbacks.setter
    def callbacks(self, value: Optional[list]) -> None:
        self._cbs = value

    @property
    def triggered(self) -> bool:
        """True once triggered (it may not have been processed yet)."""
        return self._value is not PENDING

    @property
    def processed(self) -> bool:
        """True once the callbacks have been called."""
        return self._cbs is None

    @property
    def ok(self) -> bool:
        """True if the event succeeded; AttributeError before it is triggered."""
        return self._ok

    @property
    def defused(self) -> bool:
        """True if a failure was handled, so it will not crash the run."""
        return getattr(self, "_defused", False)

    @defused.setter
    def defused(self, value: bool) -> None:
        self._defused = True

    @property
    def value(self) -> Any:
        """The value (or exception) of the event; AttributeError while pending."""
        if self._value is PENDING:
            raise AttributeError(f"value of {self!r} is not yet available")
        return self._value

    @property
    def request(self) -> "Event":
        """For a Release: the Request it releases."""
        return self.item

    def succeed(self, value: Any = None) -> "Event":
        """Trigger the event successfully with *value*; it is processed now."""
        if self._value is not PENDING:
            raise RuntimeError(f"{self!r} has already been triggered")
        self._ok = True
        self._value = value
        self.env._normal.append(self)  # == schedule(self, NORMAL, 0)
        return self

    def fail(self, exception: BaseException) -> "Event":
        """Trigger the event as failed with *exception*; processed now."""
        if self._value is not PENDING:
            raise RuntimeError(f"{self!r} has already been triggered")
        if not isinstance(exception, BaseException):
            raise TypeError(f"{exception!r} is not an exception")
        self._ok = False
        self._defused = False
        self._value = exception
        self.env._normal.append(self)
        return self

    def trigger(self, event: "Event") -> None:
        """Trigger with *event*'s outcome (usable as a callback)."""
        self._ok = event._ok
        self._value = event._value
        self._defused = False
        self.env._normal.append(self)

    def cancel(self) -> None:
        """Withdraw a store/resource request that is not granted yet."""
        if self._value is PENDING:
            kind = self._kind
            if kind == K_PUT or kind == K_REQUEST:
                self.resource.put_queue.remove(self)
            elif kind == K_GET:
                self.resource.get_queue.remove(self)

    def __enter__(self) -> "Event":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if self._value is PENDING:
            self.cancel()
        # A Request is released, as in SimPy, except on generator clean-up.
        if self._kind == K_REQUEST and exc_type is not GeneratorExit:
            self.resource.release(self)

    def __and__(self, other: "Event") -> "Condition":
        return Condition(self.env, Condition.all_events, (self, other))

    def __or__(self, other: "Event") -> "Condition":
        return Condition(self.env, Condition.any_events, (self, other))


class _Event(Event):
    """The class of every event the kernel makes (see the module doc).

    Same as :class:`Event`; its ``__init__`` is object's, so that creating
    one is a cheap C-level call and the creator sets the fields.
    """

    __slots__ = ()
    __init__ = object.__init__  # type: ignore[assignment]


class _Kind(type):
    """Metaclass of the event kinds: ``isinstance(ev, Timeout)`` tests
    ``ev._kind`` (all kernel events are ``_Event``; see the module doc)."""

    def __instancecheck__(cls, obj: Any) -> bool:
        return isinstance(obj, Event) and getattr(obj, "_kind", None) == cls._code


class Timeout(metaclass=_Kind):
    """Kind of the events made by :meth:`Environment.timeout`.

    ``Timeout(env, delay, value)`` is the same as ``env.timeout(delay, value)``.
    """

    _code = K_TIMEOUT

    def __new__(cls, env: "Environment", delay: int, value: Any = None) -> Any:  # type: ignore[misc]
        return env.timeout(delay, value)


class Initialize(metaclass=_Kind):
    """Kind of the event that starts a process (URGENT, at creation)."""

    _code = K_INIT

    def __new__(cls, env: "Environment", process: "Process") -> Any:  # type: ignore[misc]
        ev = _Event()
        ev.env = env
        ev._cbs = process
        ev._value = None
        ev._ok = True
        ev._kind = K_INIT
        env._urgent.append(ev)  # == schedule(ev, URGENT, 0)
        return ev


class _Interruption(Event):
    """Throws an :class:`Interrupt` into a process (URGENT, at once)."""

    __slots__ = ("process",)

    def __init__(self, process: "Process", cause: Any) -> None:
        env = process.env
        if process._value is not PENDING:
            raise RuntimeError(f"{process!r} has terminated and cannot be interrupted.")
        if process is env._active_proc:
            raise RuntimeError("a process is not allowed to interrupt itself")
        Event.__init__(self, env)
        self._cbs = [self._interrupt]
        self._value = Interrupt(cause)
        self._ok = False
        self._defused = True
        self.process = process
        env._urgent.append(self)

    def _interrupt(self, event: Event) -> None:
        proc = self.process
        if proc._value is not PENDING:
            return  # it died handling an earlier interrupt
        target = proc._target
        if target._cbs is proc:
            target._cbs = _NOCB
        else:
            target._cbs.remove(proc)
        proc._resume(self)


class Process(Event):
    """Runs a generator that yields events; itself an event, which triggers
    with the generator's return value (or fails with its exception).

    A process is its own callback on the events it waits for (calling it
    resumes it), so the loop can recognise it and resume it inline.
    """

    __slots__ = ("_generator", "_target", "_send")

    def __init__(self, env: "Environment", generator: Generator) -> None:
        if not hasattr(generator, "throw"):
            raise ValueError(f"{generator!r} is not a generator")
        Event.__init__(self, env)
        self._generator = generator
        self._send = generator.send  # bound once, for the loop
        self._target: Optional[Event] = Initialize(env, self)

    def __repr__(self) -> str:
        return f"<Process({self.name}) object at {id(self):#x}>"

    @property
    def name(self) -> str:
        """Name of the generator function."""
        return getattr(self._generator, "__name__", repr(self._generator))

    @property
    def target(self) -> Optional[Event]:
        """The event the process waits for (None once it has ended)."""
        return self._target

    @property
    def is_alive(self) -> bool:
        """True until the generator returns or raises."""
        return self._value is PENDING

    def interrupt(self, cause: Any = None) -> None:
        """Throw :class:`Interrupt` (*cause*) into the process, at once."""
        _Interruption(self, cause)

    def _resume(self, event: Event) -> None:
        """Send *event*'s outcome into the generator; wait on what it yields.

        The generic path (``step()``, interrupts, several waiters on one
        event); ``Environment._loop`` inlines a copy with the fast path.
        """
        env = self.env
        env._active_proc = self
        gen = self._generator
        while True:
            try:
                if event._ok:
                    event = gen.send(event._value)
                else:
                    event._defused = True
                    event = gen.throw(event._value)
            except StopIteration as stop:
                self._ok = True
                self._value = stop.value
                env._normal.append(self)
                event = None
                break
            except BaseException as exc:
                self._ok = False
                self._defused = False
                self._value = exc
                env._normal.append(self)
                event = None
                break
            try:
                cbs = event._cbs
            except AttributeError:
                raise RuntimeError(_bad_yield(self, event)) from None
            if cbs is None:
                continue  # already processed: go on at once, like SimPy
            if cbs is _NOCB:
                event._cbs = self
            elif cbs.__class__ is list:
                cbs.append(self)
            else:
                event._cbs = [cbs, self]
            break
        self._target = event
        env._active_proc = None

    __call__ = _resume


def _bad_yield(proc: Process, obj: Any) -> str:
    """Message for a process that yielded something that is not an event."""
    frame = getattr(proc._generator, "gi_frame", None)
    where = f" at {frame.f_code.co_filename}:{frame.f_lineno}" if frame else ""
    return (f'Invalid yield value "{obj}": process {proc.name!r} yielded {obj!r} '
            f"(type {type(obj).__name__})"
            f"{where}; a process may only yield events (env.timeout(), "
            f"store.get()/put(), resource.request(), processes, env.event())")


_new = object.__new__


def _clock_moved(seen: Any, kept: int) -> str:
    return (f"env.now was assigned ({seen!r}, the kernel's clock is {kept}): "
            f"only the kernel may set the simulated time")


def _process_again(carrier: Event) -> None:
    """Callback of the carrier of an event whose callbacks a StopSimulation
    interrupted: run the remaining ones on that event, then the failure check
    that processing it would have done (see Environment._run_callbacks)."""
    ev = carrier._value
    cbs = ev._cbs
    ev._cbs = None
    if cbs:
        ev.env._run_callbacks(ev, cbs)
    if not ev._ok and not ev._defused:
        raise ev._value


def _run_trigger(ev: Event) -> None:
    """Run the resource trigger of a processed request (see the kinds)."""
    kind = ev._kind
    if kind == K_COND:
        ev._build_value(ev)
    elif kind >= K_PUT:
        res = ev.resource
        if kind & 1:
            if res.get_queue:
                res._trigger_get()
        elif res.put_queue:
            res._trigger_put()


class ConditionValue:
    """Result of a condition: its processed events in order, with dict-like
    access to their values."""

    __slots__ = ("events",)

    def __init__(self) -> None:
        self.events: list = []

    def __getitem__(self, key: Event) -> Any:
        if key not in self.events:
            raise KeyError(str(key))
        return key._value

    def __contains__(self, key: Event) -> bool:
        return key in self.events

    def __eq__(self, other: object) -> bool:
        if isinstance(other, ConditionValue):
            return self.events == other.events
        if isinstance(other, dict):
            return self.todict() == other
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __iter__(self):
        return iter(self.events)

    def keys(self):
        """The events."""
        return iter(self.events)

    def values(self):
        """Their values."""
        return (e._value for e in self.events)

    def items(self):
        """(event, value) pairs."""
        return ((e, e._value) for e in self.events)

    def todict(self) -> dict:
        """A plain dict event -> value."""
        return {e: e._value for e in self.events}

    def __repr__(self) -> str:
        return f"<ConditionValue {self.todict()}>"


class Condition(Event):
    """Triggers once ``evaluate(events, processed_count)`` is true; fails as
    soon as one of *events* fails.  SimPy's algorithm.

    Two shortcuts, neither changing the order: the condition itself is the
    callback it puts on its events (``__call__`` is SimPy's ``_check``),
    stored like a single waiting process when it is an event's only one; and
    SimPy's ``_build_value``, always the condition's first callback, is run by
    the loop from the event's kind (K_COND), so that a process waiting on the
    condition stays a single waiter (resumed inline, fast path and all).
    """

    __slots__ = ("_evaluate", "_events", "_count", "_need", "_nested")

    def __init__(self, env: "Environment", evaluate, events: Iterable[Event]) -> None:
        self.env = env
        self._cbs = _NOCB
        self._value = PENDING
        self._kind = K_COND
        self._evaluate = evaluate
        self._events = events = events if events.__class__ is tuple else tuple(events)
        self._count = 0
        # Events that must be processed for success (None: ask evaluate).
        self._need = (len(events) if evaluate is Condition.all_events else
                      1 if evaluate is Condition.any_events else None)
        self._nested = False
        if not events:
            self.succeed(ConditionValue())
            return
        for ev in events:
            if ev.env is not env:
                raise ValueError("it is not allowed to mix events from different environments")
            if ev._kind == K_COND and isinstance(ev, Condition):
                self._nested = True
        for ev in events:
            cbs = ev._cbs
            if cbs is None:
                self(ev)
            elif cbs is _NOCB:
                ev._cbs = self
            elif cbs.__class__ is list:
                cbs.append(self)
            else:
                ev._cbs = [cbs, self]

    def _populate_value(self, value: "ConditionValue") -> None:
        out = value.events
        for ev in self._events:
            if ev._kind == K_COND and isinstance(ev, Condition):
                ev._populate_value(value)
            elif ev._cbs is None:
                out.append(ev)

    def _build_value(self, event: Event) -> None:
        """SimPy's first callback of a condition (run from the kind)."""
        if self._nested:
            self._remove_check_callbacks()
            if event._ok:
                self._value = value = ConditionValue()
                self._populate_value(value)
            return
        # No nested condition: both loops in one.
        value = ConditionValue() if event._ok else None
        for ev in self._events:
            cbs = ev._cbs
            if cbs is None:
                if value is not None:
                    value.events.append(ev)
            elif cbs is self:
                ev._cbs = _NOCB
            elif cbs.__class__ is list and self in cbs:
                cbs.remove(self)
        if value is not None:
            self._value = value

    def _remove_check_callbacks(self) -> None:
        # Break the reference cycle with events that are still pending.
        for ev in self._events:
            cbs = ev._cbs
            if cbs is self:
                ev._cbs = _NOCB
            elif cbs.__class__ is list and self in cbs:
                cbs.remove(self)
            if ev._kind == K_COND and isinstance(ev, Condition):
                ev._remove_check_callbacks()

    def __call__(self, event: Event) -> None:
        """SimPy's ``_check``: count *event*; fail or succeed if due."""
        if self._value is not PENDING:
            return
        self._count = count = self._count + 1
        if not event._ok:
            event._defused = True
            self.fail(event._value)
            return
        need = self._need
        if count >= need if need is not None else self._evaluate(self._events, count):
            self._ok = True
            self._value = None
            self.env._normal.append(self)  # == succeed()

    _check = __call__

    def __repr__(self) -> str:
        return f"<Condition({self._evaluate.__name__}, {self._events!r}) object at {id(self):#x}>"

    @staticmethod
    def all_events(events: tuple, count: int) -> bool:
        """True when every event has been processed."""
        return len(events) == count

    @staticmethod
    def any_events(events: tuple, count: int) -> bool:
        """True when at least one event has been processed."""
        return count > 0 or len(events) == 0


class AllOf(Condition):
    """Condition met when all *events* have succeeded."""

    __slots__ = ()

    def __init__(self, env: "Environment", events: Iterable[Event]) -> None:
        Condition.__init__(self, env, Condition.all_events, events)


class AnyOf(Condition):
    """Condition met when one of *events* has succeeded."""

    __slots__ = ()

    def __init__(self, env: "Environment", events: Iterable[Event]) -> None:
        Condition.__init__(self, env, Condition.any_events, events)


class Environment:
    """The simulation clock and the schedule of pending events.

    Time is an int (the caller's unit), starting at *initial_time*.  Pending
    events are in a heap of ``(time, priority, seq, event)`` and in two FIFOs
    for events scheduled at ``now`` with delay 0 (URGENT and NORMAL).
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
        # True whenever the heap may hold an entry at time ``now`` (see _pop).
        self._hot = False
        self._active_proc: Optional[Process] = None
        self._processed = 0

    @property
    def active_process(self) -> Optional[Process]:
        """The process whose generator is running, else None."""
        return self._active_proc

    @property
    def events_processed(self) -> int:
        """Number of events processed so far (each one's callbacks ran once)."""
        return self._processed

    def process(self, generator: Generator) -> Process:
        """Start a :class:`Process` running *generator*, now (URGENT)."""
        # Process.__init__ and Initialize inlined (three calls fewer).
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
        ev = _Event()
        ev.env = self
        ev._cbs = p
        ev._value = None
        ev._ok = True
        ev._kind = K_INIT
        self._urgent.append(ev)  # == schedule(ev, URGENT, 0)
        p._target = ev
        return p

    def timeout(self, delay: int = 0, value: Any = None) -> Timeout:
        """An event processed *delay* (an int >= 0) units from now."""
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
        """A new pending :class:`Event`, for ``succeed``/``fail`` later."""
        ev = _Event()
        ev.env = self
        ev._cbs = _NOCB
        ev._value = PENDING
        ev._kind = K_EVENT
        return ev

    def all_of(self, events: Iterable[Event]) -> AllOf:
        """Condition waiting for all *events*."""
        return AllOf(self, events)

    def any_of(self, events: Iterable[Event]) -> AnyOf:
        """Condition waiting for one of *events*."""
        return AnyOf(self, events)

    def schedule(self, event: Event, priority: int = NORMAL, delay: int = 0) -> None:
        """Schedule *event* for processing at ``now + delay`` with *priority*."""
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
        """Time of the next scheduled event, or :data:`Infinity`."""
        if self._urgent or self._normal:
            return self.now
        return self._queue[0][0] if self._queue else Infinity

    def _pop(self) -> Event:
        # Next event in key order.  A FIFO event has a larger sequence number
        # than any heap entry with the same time and priority (those were
        # scheduled at an earlier time), so the heap goes first only if its
        # head is at ``now`` with a priority not above the FIFO's.  Such heap
        # entries exist only if they were in the heap when time advanced to
        # ``now`` (timeouts have delay > 0), or after an exotic schedule() or a
        # carrier; ``_hot`` records that.
        queue = self._queue
        if self._urgent:
            if self._hot and queue and queue[0][0] == self.now and queue[0][1] <= URGENT:
                return heappop(queue)[3]
            return self._urgent.popleft()
        if self._normal:
            if self._hot and queue and queue[0][0] == self.now and queue[0][1] <= NORMAL:
                return heappop(queue)[3]
            return self._normal.popleft()
        if queue:
            self.now, _, _, ev = heappop(queue)
            self._hot = bool(queue) and queue[0][0] == self.now
            return ev
        raise EmptySchedule()

    def step(self) -> None:
        """Process the next event (only that one); EmptySchedule if none."""
        ev = self._pop()
        self._processed += 1
        cbs = ev._cbs
        ev._cbs = None
        _run_trigger(ev)
        if cbs.__class__ is list:
            self._run_callbacks(ev, cbs)
        elif cbs is not _NOCB:
            cbs(ev)
        if not ev._ok and not ev._defused:
            raise ev._value

    def _run_callbacks(self, ev: Event, cbs: list) -> None:
        try:
            for cb in cbs:
                cb(ev)
        except StopSimulation:
            self._stopped_in_callbacks(ev, cbs, cb)
            raise

    def _stopped_in_callbacks(self, ev: Event, cbs: list, cb: Any) -> None:
        """Callback *cb* of *ev* raised StopSimulation: keep the rest for later.

        SimPy keeps the callbacks not run yet and reschedules the event
        (priority -1, so it is processed first when the run resumes).
        Rescheduled as itself, a request would run its resource trigger (from
        its kind) a second time; so a carrier event is scheduled that runs
        only the remaining callbacks on *ev*.
        """
        ev._cbs = cbs[cbs.index(cb) + 1:]
        carrier = _Event()
        carrier.env = self
        carrier._kind = K_EVENT
        carrier._ok = True
        carrier._value = ev
        carrier._cbs = _process_again
        self._hot = True
        self._seq = seq = self._seq + 1
        heappush(self._queue, (self.now, -1, seq, carrier))

    def run(self, until: Any = None) -> Any:
        """Process events until none is left, or until time *until* (events
        at that time are not processed), or until event *until* has been
        processed (then its value is returned)."""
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
            self._loop()
        except StopSimulation as stop:
            return stop.args[0]
        if until is not None:
            raise RuntimeError(f'No scheduled events left but "until" event '
                               f'was not triggered: {until!r}')
        return None

    def _loop(self) -> None:
        """step() until the schedule is empty, with the queues in locals and
        the resumption of a single waiting process (Process._resume) inlined.

        Fast path: when that process yields an event that is already
        triggered and will certainly be the next event processed, process it
        right here and go on with the generator, instead of queueing it and
        coming back.  "Certainly" means: (1) the process was the event's only
        callback, so nothing else runs before the loop picks the next event;
        (2) the yielded event has no callbacks (its resource trigger, if any,
        is run here as the loop would run it); (3) it is the head of the
        NORMAL FIFO, the urgent FIFO is empty and no heap entry is at ``now``
        with priority <= NORMAL, or it is the heap's head and both FIFOs are
        empty.  The loop would then pop it next and do the same, in the same
        order.
        """
        queue = self._queue
        urgent = self._urgent
        normal = self._normal
        upop = urgent.popleft
        npop = normal.popleft
        nappend = normal.append
        now = self.now
        n = 0  # events processed here; added to _processed on the way out
        try:
            while True:
                # Pick the next event: the order rule of _pop(), inlined.
                if urgent:
                    if self._hot and queue and queue[0][0] == now and queue[0][1] <= URGENT:
                        ev = heappop(queue)[3]
                    else:
                        ev = upop()
                elif normal:
                    if not self._hot:
                        ev = npop()
                    elif queue and queue[0][0] == now and queue[0][1] <= NORMAL:
                        ev = heappop(queue)[3]
                    else:
                        self._hot = bool(queue) and queue[0][0] == now
                        ev = npop()
                elif queue:
                    if self.now != now:
                        raise RuntimeError(_clock_moved(self.now, now))
                    now, _, _, ev = heappop(queue)
                    self.now = now
                    # Entries at ``now`` are those in the heap already: later ones
                    # come only from schedule(ev, p, 0) or a carrier, which set it.
                    self._hot = bool(queue) and queue[0][0] == now
                else:
                    return
                n += 1
                proc = ev._cbs
                ev._cbs = None
                # The resource trigger first (SimPy's callbacks[0]); Store's
                # is inlined, being the hot case (Store._trigger_get/_put).
                kind = ev._kind
                if kind >= K_PUT:
                    if kind == K_PUT:
                        res = ev.resource
                        if res.get_queue and res.items:
                            g = res.get_queue.popleft()
                            g._ok = True
                            g._value = res.items.popleft()
                            nappend(g)
                    elif kind == K_GET:
                        res = ev.resource
                        if res.put_queue and len(res.items) < res._capacity:
                            g = res.put_queue.popleft()
                            res.items.append(g.item)
                            g._ok = True
                            g._value = None
                            nappend(g)
                    elif kind == K_COND:
                        ev._build_value(ev)
                    elif kind == K_REQUEST:
                        if ev.resource.get_queue:
                            ev.resource._trigger_get()
                    elif ev.resource.put_queue:
                        ev.resource._trigger_put()
                if proc.__class__ is not Process:
                    if proc.__class__ is list:
                        self._active_proc = None  # (see the end of a resume)
                        try:  # _run_callbacks(ev, proc) inlined
                            for cb in proc:
                                cb(ev)
                        except StopSimulation:
                            self._stopped_in_callbacks(ev, proc, cb)
                            raise
                    elif proc is not _NOCB:
                        # A subclass of Process (resumed the generic way), a
                        # Condition, or a carrier's callback (_run_callbacks).
                        self._active_proc = None
                        proc(ev)
                    if not ev._ok and not ev._defused:
                        raise ev._value
                    continue
                # Process._resume(proc, ev) inlined, with the fast path.  No
                # failure check afterwards: a process defuses what it gets.
                self._active_proc = proc
                send = proc._send
                while True:
                    try:
                        if ev._ok:
                            ev = send(ev._value)
                        else:
                            ev._defused = True
                            ev = proc._generator.throw(ev._value)
                    except StopIteration as stop:
                        proc._ok = True
                        proc._value = stop.value
                        nappend(proc)
                        ev = None  # SimPy: an ended process has no target
                        break
                    except BaseException as exc:
                        proc._ok = False
                        proc._defused = False
                        proc._value = exc
                        nappend(proc)
                        ev = None  # SimPy: an ended process has no target
                        break
                    try:
                        cbs = ev._cbs
                    except AttributeError:
                        raise RuntimeError(_bad_yield(proc, ev)) from None
                    if cbs is _NOCB:
                        if ev._value is PENDING or urgent:
                            ev._cbs = proc
                            break
                        if normal:
                            if normal[0] is not ev or (self._hot and queue and
                                    queue[0][0] == now and queue[0][1] <= NORMAL):
                                ev._cbs = proc
                                break
                            npop()
                        elif queue and queue[0][3] is ev:
                            if self.now != now:
                                raise RuntimeError(_clock_moved(self.now, now))
                            now = heappop(queue)[0]
                            self.now = now
                            self._hot = bool(queue) and queue[0][0] == now
                        else:
                            ev._cbs = proc
                            break
                        # Process ev here, exactly as the loop would (the
                        # trigger code is repeated: a call would cost more).
                        n += 1
                        ev._cbs = None
                        proc._target = ev  # what resuming would have set
                        kind = ev._kind
                        if kind >= K_PUT:
                            if kind == K_PUT:
                                res = ev.resource
                                if res.get_queue and res.items:
                                    g = res.get_queue.popleft()
                                    g._ok = True
                                    g._value = res.items.popleft()
                                    nappend(g)
                            elif kind == K_GET:
                                res = ev.resource
                                if res.put_queue and len(res.items) < res._capacity:
                                    g = res.put_queue.popleft()
                                    res.items.append(g.item)
                                    g._ok = True
                                    g._value = None
                                    nappend(g)
                            elif kind == K_COND:
                                ev._build_value(ev)
                            elif kind == K_REQUEST:
                                if ev.resource.get_queue:
                                    ev.resource._trigger_get()
                            elif ev.resource.put_queue:
                                ev.resource._trigger_put()
                        continue
                    if cbs is None:
                        continue  # already processed: go on at once, like SimPy
                    if cbs.__class__ is list:
                        cbs.append(proc)
                    else:
                        ev._cbs = [cbs, proc]
                    break
                proc._target = ev
                # env.active_process stays ``proc`` until other code runs: the
                # next resume sets it, callbacks above and the exit reset it
                # (trigger code in between does not read it).
        finally:
            self._active_proc = None
            self._processed += n
