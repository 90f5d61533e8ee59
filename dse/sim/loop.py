"""The event loop of :meth:`Environment.run <dse.sim.core.Environment.run>`.

:func:`run_events` processes events until the schedule is empty: the same
events, in the same order, with the same effects as calling
:meth:`Environment.step <dse.sim.core.Environment.step>` (the general path:
pick the next event, run its trigger, run its callbacks) until it raises
EmptySchedule, only faster.  It is equal to the general path because of the
invariants below; code that changes one of them must change this loop too.

The heap and the two FIFOs (``env._queue``, ``env._urgent``, ``env._normal``)

H1. Every scheduled event has the key ``(time, priority, seq)`` and is
    processed in increasing key order.  The heap holds
    ``(time, priority, seq, event)`` entries; the FIFOs hold the events
    scheduled at ``now`` with delay 0 and priority URGENT (``_urgent``) or
    NORMAL (``_normal``), in the order they were scheduled.
H2. A FIFO event's seq is larger than that of every heap entry with the same
    time and priority: those were scheduled at an earlier simulated time.  So
    the head of a FIFO comes first unless the heap's head is at ``now`` with
    a priority not above the FIFO's.
H3. ``env._hot`` is True whenever the heap may hold an entry at ``now``.
    Such entries come only from a time advance that leaves more entries at
    the new time (the pick sets ``_hot`` then), from ``schedule(ev, p, 0)``
    with a priority other than URGENT and NORMAL, and from a carrier
    (:func:`stopped_in_callbacks`); the last two set ``_hot`` themselves.
    A timeout has delay > 0 and never adds an entry at ``now``.
H4. ``env.now`` is written only here and by ``Environment._pop``: the loop
    keeps the time in a local and checks, at every time advance, that the
    attribute still equals it (RuntimeError otherwise).

The events

E1. Every event in a queue is triggered (``_ok`` and ``_value`` set) and not
    yet processed; the loop and ``step()`` alone set ``_cbs`` to None.
E2. ``ev._cbs`` is ``_NOCB`` (no callback yet), an instance of exactly
    :class:`Process` (the event's single waiter), another single callable (a
    Condition, a carrier's function, an instance of a subclass of Process),
    a list of callables, or None once processed.  A process waits on one
    event at a time and is then that event's ``_target``; an interrupt takes
    it out of that event's ``_cbs`` before resuming it.
E3. ``ev._kind`` says what runs before the callbacks, SimPy's first
    callback: a Condition's value builder (K_COND), a request's resource
    trigger (K_PUT ... K_RELEASE, see S1), nothing otherwise.

The stores and resources

S1. A request event's ``resource`` has ``put_queue``, ``get_queue``,
    ``_trigger_put()`` and ``_trigger_get()``.  A processed put-like request
    (odd kind: K_PUT, K_REQUEST) tries the head of the get queue
    (``_trigger_get``), a get-like one (even kind: K_GET, K_RELEASE) the head
    of the put queue (``_trigger_put``).  A trigger does nothing when its
    queue is empty, so the loop calls it only when the queue is not.
S2. Triggers and value builders schedule only with ``env._normal.append``
    (NORMAL, delay 0) and do not read ``env.active_process``.

The fast paths, each equal to the general path under the invariants:

F1. The pick (``Environment._pop``) inlined, with ``now`` in a local (H1-H4).
F2. A single waiting process (E2) is resumed inline rather than called.
F3. When that process yields an event that is certainly the next one to be
    processed, the loop processes it at once and goes on with the generator,
    instead of queueing the process and picking the event.  "Certainly":
    (a) the process was the only callback of the event that resumed it, so
    nothing else runs before the next pick; (b) the yielded event has no
    callbacks (its trigger, E3, runs here as the pick would run it); (c) it
    is the head of the NORMAL FIFO, the URGENT FIFO is empty and no heap
    entry is at ``now`` with priority <= NORMAL (H2, H3), or it is the head
    of the heap and both FIFOs are empty.  The pick would take this very
    event next and run the same code in the same order.
F4. ``env.active_process`` is reset only where code other than the resumed
    process could read it: before a callback runs and when the loop exits
    (S2: triggers do not read it).
"""

from __future__ import annotations

from heapq import heappop, heappush
from typing import Any

from .events import (_NOCB, K_COND, K_PUT, NORMAL, URGENT, Event, Process,
                     _add_callback, _bad_yield)
from .exceptions import StopSimulation

__all__ = ["run_events"]


def stopped_in_callbacks(ev: Event, cbs: list, cb: Any) -> None:
    """Callback *cb* of *ev*'s list *cbs* raised StopSimulation: keep the
    callbacks after it, to run first when the run resumes.

    SimPy keeps them on *ev* and schedules *ev* again with priority -1.
    Scheduled again as itself, a request would run its resource trigger (E3)
    a second time; so a *carrier* event is scheduled at that key instead,
    whose callback runs only the remaining callbacks of *ev*, then the
    failure check that processing *ev* does.
    """
    env = ev.env
    ev._cbs = cbs[cbs.index(cb) + 1:]
    carrier = env.event()
    carrier._ok = True
    carrier._value = ev
    carrier._cbs = _process_again
    env._hot = True  # an entry at now (H3)
    env._seq = seq = env._seq + 1
    heappush(env._queue, (env.now, -1, seq, carrier))


def _process_again(carrier: Event) -> None:
    """The carrier's callback: run the callbacks kept on the event it
    carries, then raise that event's exception if it failed undefused."""
    ev = carrier._value
    cbs = ev._cbs
    ev._cbs = None
    _run_callbacks(ev, cbs)
    if not ev._ok and not ev._defused:
        raise ev._value


def _run_callbacks(ev: Event, cbs: list) -> None:
    """Call each of *cbs* with *ev*, in order; if one raises StopSimulation
    (the end of ``run(until=ev)``), keep the rest for later and re-raise."""
    try:
        for cb in cbs:
            cb(ev)
    except StopSimulation:
        stopped_in_callbacks(ev, cbs, cb)
        raise


def _clock_moved(seen: Any, kept: int) -> str:
    return (f"env.now was assigned ({seen!r}, the kernel's clock is {kept}): "
            f"only the kernel may set the simulated time")


def run_events(env: Any, once: bool = False) -> None:
    """Process the events of *env* in key order until none is left, or,
    with *once*, only the next one.

    Exceptions from the model (a failed event nobody defused, a callback's
    StopSimulation) go out of this function; ``env.events_processed`` and
    ``env.active_process`` are right on every way out.
    """
    queue = env._queue
    urgent = env._urgent
    normal = env._normal
    upop = urgent.popleft
    npop = normal.popleft
    nappend = normal.append
    now = env.now
    n = 0  # events processed here; added to env._processed on the way out
    k_put, k_cond, nocb, process = K_PUT, K_COND, _NOCB, Process  # locals: faster
    try:
        while True:
            # The next event by key (H1-H3).
            if urgent:
                if env._hot and queue and queue[0][0] == now and queue[0][1] <= URGENT:
                    ev = heappop(queue)[3]
                else:
                    ev = upop()
            elif normal:
                if not env._hot:
                    ev = npop()
                elif queue and queue[0][0] == now and queue[0][1] <= NORMAL:
                    ev = heappop(queue)[3]
                else:
                    env._hot = queue[0][0] == now if queue else False
                    ev = npop()
            elif queue:
                if env.now != now:
                    raise RuntimeError(_clock_moved(env.now, now))
                now, _, _, ev = heappop(queue)
                env.now = now
                env._hot = queue[0][0] == now if queue else False
            else:
                return
            n += 1
            proc = ev._cbs
            ev._cbs = None
            kind = ev._kind
            if kind >= k_put:  # E3, S1
                if kind == k_cond:
                    ev._build_value(ev)
                elif kind & 1:
                    if ev.resource.get_queue:
                        ev.resource._trigger_get()
                elif ev.resource.put_queue:
                    ev.resource._trigger_put()
            if proc.__class__ is not process:
                if proc is not nocb:
                    env._active_proc = None  # F3
                    if proc.__class__ is list:
                        _run_callbacks(ev, proc)
                    else:
                        proc(ev)
                if not ev._ok and not ev._defused:
                    raise ev._value
                if once:
                    return
                continue
            # F2: Process._resume(proc, ev) inlined.  No failure check
            # afterwards: a process defuses what it is sent.
            env._active_proc = proc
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
                    ev = None  # an ended process has no target
                    break
                except BaseException as exc:
                    proc._ok = False
                    proc._defused = False
                    proc._value = exc
                    nappend(proc)
                    ev = None
                    break
                try:
                    cbs = ev._cbs
                except AttributeError:
                    raise RuntimeError(_bad_yield(proc, ev)) from None
                if cbs is nocb:
                    ev._cbs = proc
                    break
                if cbs is not None:
                    _add_callback(ev, proc)
                    break
                # Processed already: send its outcome at once, as SimPy does.
            proc._target = ev
            # env.active_process stays proc until other code runs (F3).
            if once:
                return
    finally:
        env._active_proc = None
        env._processed += n
