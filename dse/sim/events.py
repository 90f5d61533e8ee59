"""Events, processes and conditions (SimPy's ``simpy.events``).

An event is *pending* until triggered (by ``succeed()``, ``fail()`` or its
maker), which schedules it; it is *processed* when the event loop takes it
from the schedule and calls its callbacks.  A :class:`Process` runs a
generator that yields events and is resumed when each is processed; a
:class:`Condition` waits for several events.

Two layout choices serve the event loop (:mod:`dse.sim.loop`), which reads
these fields directly:

* every event the kernel makes is an instance of one class, ``_Event``:
  CPython 3.11 specialises attribute access per type, and a loop that sees
  five event classes at one bytecode runs unspecialised, about 15 % slower
  overall.  ``Timeout``, ``Initialize`` and the request kinds of
  :mod:`dse.sim.resources` are therefore *kinds*, not classes: ``isinstance``
  works through a metaclass that compares the event's ``_kind``;
* ``Event._cbs`` holds the callbacks compactly (see ``_NOCB``), and
  ``Event._kind`` says what processing runs before the callbacks (SimPy's
  first callback: a request's resource trigger, a condition's value
  builder).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Generator, Iterable, Optional

from .exceptions import Interrupt

if TYPE_CHECKING:
    from .core import Environment

__all__ = [
    "Event", "Timeout", "Initialize", "Process", "Condition", "ConditionValue",
    "AllOf", "AnyOf", "PENDING", "URGENT", "NORMAL",
]

PENDING: Any = object()
"""Sentinel value of an event that has not been triggered yet."""
URGENT = 0
"""Priority of process start-ups, interrupts and ``run(until=t)`` stops."""
NORMAL = 1
"""Priority of everything else: timeouts, succeed/fail, process ends."""

# ``Event._cbs`` holds the callbacks compactly: _NOCB (none yet), a Process
# (the single waiter, by far the common case: no list to build, append to or
# iterate), another single callable (a Condition waiting on the event, a
# carrier's function), a list of callables, or None once processed.
# ``Event.callbacks`` turns the single forms into a list when a model asks.
_NOCB: Any = ()

# Event kinds (``Event._kind``).  Odd kinds from K_PUT up to K_RELEASE are
# put-like requests: processing one tries the head of its resource's get
# queue (``resource._trigger_get()``); even ones are get-like and try the
# head of the put queue (``resource._trigger_put()``).  SimPy makes that
# trigger the request's first callback.  K_COND: a Condition, whose value is
# built first when it is processed (SimPy's ``_build_value``, its first
# callback).
K_EVENT, K_TIMEOUT, K_INIT, K_PUT, K_GET, K_REQUEST, K_RELEASE, K_COND = range(8)
_KIND_NAMES = ("Event", "Timeout", "Initialize", "StorePut", "StoreGet",
               "Request", "Release", "Condition")


def _add_callback(ev: "Event", cb: Any) -> None:
    """Append *cb* to the callbacks of *ev*, which is not processed yet."""
    cbs = ev._cbs
    if cbs is _NOCB:
        ev._cbs = cb
    elif cbs.__class__ is list:
        cbs.append(cb)
    else:
        ev._cbs = [cbs, cb]


def _remove_callback(ev: "Event", cb: Any) -> None:
    """Take *cb* out of the callbacks of *ev* if it is there."""
    cbs = ev._cbs
    if cbs is cb:
        ev._cbs = _NOCB
    elif cbs.__class__ is list and cb in cbs:
        cbs.remove(cb)


class Event:
    """An event that may happen at some point in simulated time.

    ``Event(env)`` is pending until :meth:`succeed` or :meth:`fail` triggers
    it, which schedules it for processing at the current time; when it is
    processed, its :attr:`callbacks` are called with the event and then set
    to None.  Store and resource requests are events too: ``resource``,
    ``item`` (a put's item; a release's request) and ``usage_since`` (a
    granted request's grant time) are theirs, ``proc`` is the process that
    made them (None outside one); they can be cancelled, and used in
    ``with`` (a Request is released at the end of the block).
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
        """The list of callables called with the event when it is processed,
        in order; None once processed.  Models may append to it."""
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
        """True once triggered (scheduled, perhaps not processed yet)."""
        return self._value is not PENDING

    @property
    def processed(self) -> bool:
        """True once processed (its callbacks have been called)."""
        return self._cbs is None

    @property
    def ok(self) -> bool:
        """True if the event succeeded; AttributeError before it is triggered."""
        return self._ok

    @property
    def defused(self) -> bool:
        """True if the event's failure was handled (a process it was thrown
        into, a condition, or a model that set it), so that it is not raised
        out of ``run()``.  Setting it (to anything) defuses the event."""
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
        """Trigger the event with *value* and schedule it at the current
        time (NORMAL); return the event.  RuntimeError if it is triggered
        already."""
        if self._value is not PENDING:
            raise RuntimeError(f"{self!r} has already been triggered")
        self._ok = True
        self._value = value
        self.env._normal.append(self)  # == schedule(self, NORMAL, 0)
        return self

    def fail(self, exception: BaseException) -> "Event":
        """Trigger the event as failed with *exception* and schedule it at
        the current time (NORMAL); return the event.  RuntimeError if it is
        triggered already, TypeError if *exception* is not one."""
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
        """Trigger the event with *event*'s outcome (success and value, or
        failure and exception) and schedule it now; usable as a callback."""
        self._ok = event._ok
        self._value = event._value
        self._defused = False
        self.env._normal.append(self)

    def cancel(self) -> None:
        """Withdraw a store put/get or resource request that is waiting
        (not granted); no effect on one granted, or on any other event."""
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
        """``a & b``: a condition met when both events have succeeded."""
        return Condition(self.env, Condition.all_events, (self, other))

    def __or__(self, other: "Event") -> "Condition":
        """``a | b``: a condition met when one of the events has succeeded."""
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
    """Kind of the event that starts a process: scheduled URGENT when the
    process is made.  ``Initialize(env, process)`` makes and schedules one."""

    _code = K_INIT

    def __new__(cls, env: "Environment", process: "Process") -> Any:  # type: ignore[misc]
        return _initialize(env, process)


def _initialize(env: "Environment", process: "Process") -> "Event":
    """Schedule and return the event that starts *process*: URGENT, now,
    with the process as its only callback."""
    ev = _Event()
    ev.env = env
    ev._cbs = process
    ev._value = None
    ev._ok = True
    ev._kind = K_INIT
    env._urgent.append(ev)  # == schedule(ev, URGENT, 0)
    return ev


class _Interruption(Event):
    """The event of :meth:`Process.interrupt`: scheduled URGENT now, it
    throws an :class:`Interrupt` into the process when processed (unless the
    process has ended by then).  RuntimeError for a process that has ended,
    or for one interrupting itself."""

    __slots__ = ("process",)

    def __init__(self, process: "Process", cause: Any) -> None:
        env = process.env
        if process._value is not PENDING:
            raise RuntimeError(f"{process!r} has terminated and cannot be interrupted.")
        if process is env._active_proc:
            raise RuntimeError("a process is not allowed to interrupt itself")
        Event.__init__(self, env)
        self._cbs = self._interrupt
        self._value = Interrupt(cause)
        self._ok = False
        self._defused = True
        self.process = process
        env._urgent.append(self)

    def _interrupt(self, event: Event) -> None:
        proc = self.process
        if proc._value is not PENDING:
            return  # it ended handling another interrupt
        _remove_callback(proc._target, proc)
        proc._resume(self)


class Process(Event):
    """``Process(env, generator)`` runs *generator*, which yields events: it
    starts now (URGENT) and is resumed with each yielded event's value once
    that event is processed (a failed event's exception is thrown into it).
    The process is an event itself, triggered with the generator's return
    value, or failed with the exception that left it.  ValueError if
    *generator* is not a generator.  ``env.process(generator)`` is the same,
    faster.  Subclasses may pass their own generator to ``__init__``.

    A process is its own callback on the event it waits for (calling it
    resumes it), so the loop can recognise it and resume it inline.
    """

    __slots__ = ("_generator", "_target", "_send")

    def __init__(self, env: "Environment", generator: Generator) -> None:
        if not hasattr(generator, "throw"):
            raise ValueError(f"{generator!r} is not a generator")
        Event.__init__(self, env)
        self._generator = generator
        self._send = generator.send  # bound once, for the loop
        self._target: Optional[Event] = _initialize(env, self)

    def __repr__(self) -> str:
        return f"<Process({self.name}) object at {id(self):#x}>"

    @property
    def name(self) -> str:
        """The name of the generator's function."""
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
        """Throw ``Interrupt(cause)`` into the process, now (URGENT, before
        the NORMAL events due now); it stops waiting on its target.
        RuntimeError if the process has ended or is the one running."""
        _Interruption(self, cause)

    def _resume(self, event: Event) -> None:
        """Send *event*'s outcome into the generator and wait on what it
        yields (at once again for an event processed already).

        The general path: interrupts, a process among several callbacks of
        one event, subclasses of Process.  The event loop inlines it for the
        single waiting process (:func:`dse.sim.loop.run_events`).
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
                self.succeed(stop.value)
                event = None  # an ended process has no target
                break
            except BaseException as exc:
                self.fail(exc)
                event = None
                break
            if not isinstance(event, Event):
                raise RuntimeError(_bad_yield(self, event))
            if event._cbs is not None:
                _add_callback(event, self)
                break
            # Processed already: send its outcome at once, as SimPy does.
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


class ConditionValue:
    """The value of a condition: the events processed by the time it was,
    in the order of the condition's events (nested conditions flattened), with
    dict-like access to their values (``value[ev]``, ``keys()``, ``values()``,
    ``items()``, ``todict()``); equal to a ConditionValue with the same
    events or to the dict ``todict()`` gives."""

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
        """The events, in order."""
        return iter(self.events)

    def values(self):
        """The events' values, in order."""
        return (e._value for e in self.events)

    def items(self):
        """``(event, value)`` pairs, in order."""
        return ((e, e._value) for e in self.events)

    def todict(self) -> dict:
        """A dict event -> value."""
        return {e: e._value for e in self.events}

    def __repr__(self) -> str:
        return f"<ConditionValue {self.todict()}>"


class Condition(Event):
    """``Condition(env, evaluate, events)`` succeeds once
    ``evaluate(events, count)`` is true, *count* being the number of its
    events processed so far, and fails as soon as one of them fails (with
    that event's exception, which it defuses).  Its value is a
    :class:`ConditionValue`.  ValueError if *events* belong to another
    environment.  SimPy's algorithm.

    Two shortcuts, neither changing the order: the condition itself is the
    callback it puts on its events (``__call__`` is SimPy's ``_check``),
    stored like a single waiting process when it is an event's only one; and
    SimPy's ``_build_value``, the condition's first callback, is run by the
    loop from the event's kind (K_COND), so that a process waiting on the
    condition stays a single waiter, resumed inline.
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
            if ev._cbs is None:
                self(ev)
            else:
                _add_callback(ev, self)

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
            if ev._cbs is not None:
                _remove_callback(ev, self)
            elif value is not None:
                value.events.append(ev)
        if value is not None:
            self._value = value

    def _remove_check_callbacks(self) -> None:
        """Stop waiting on the events not processed (and break the
        reference cycle with them), in nested conditions too."""
        for ev in self._events:
            _remove_callback(ev, self)
            if ev._kind == K_COND and isinstance(ev, Condition):
                ev._remove_check_callbacks()

    def __call__(self, event: Event) -> None:
        """SimPy's ``_check``, called when one of the events is processed:
        count *event*; fail or succeed the condition if that is due."""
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
    """``AllOf(env, events)``: a condition met when all *events* have succeeded."""

    __slots__ = ()

    def __init__(self, env: "Environment", events: Iterable[Event]) -> None:
        Condition.__init__(self, env, Condition.all_events, events)


class AnyOf(Condition):
    """``AnyOf(env, events)``: a condition met when one of *events* has succeeded."""

    __slots__ = ()

    def __init__(self, env: "Environment", events: Iterable[Event]) -> None:
        Condition.__init__(self, env, Condition.any_events, events)

