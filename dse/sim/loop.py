"""The event loop: :func:`run_events` processes the events of an
:class:`~dse.sim.core.Environment` in SimPy's order.

SimPy's rule (``simpy.core.Environment.step``): take the scheduled event
with the smallest key ``(time, priority, seq)``, set the clock to its time,
mark it processed and call its callbacks in order, the first of which is a
request's resource trigger or a condition's value builder.
``Environment.run`` calls :func:`run_events` for the whole schedule,
``Environment.step`` for one event.  The loop keeps SimPy's order while
doing less work per event; it relies on these invariants, and code that
breaks one must change the loop too.

The schedule (``env._queue``, ``env._urgent``, ``env._normal``)

H1. The heap holds ``(time, priority, seq, event)`` entries.  The URGENT and
    NORMAL FIFOs hold, in the order scheduled, the events scheduled at
    ``now`` with delay 0 and priority URGENT or NORMAL: most events
    (``succeed()``, grants, process starts and ends), which then cost a
    deque append and pop instead of a heap push and pop.
H2. In key order, a FIFO event comes after every heap entry with the same
    time and priority: the FIFOs take every delay-0 event of priority URGENT
    and NORMAL, so such a heap entry was pushed before the clock reached its
    time, and the FIFO event after.  So a FIFO's head is the next event
    unless the heap's head is at ``now`` with a priority not above the
    FIFO's (the pick checks exactly that).
H3. ``env._hot`` is True whenever the heap may hold an entry at ``now``.
    Such entries come from a time advance that leaves more entries at the
    new time (the pick sets ``_hot`` then), from ``schedule(ev, p, 0)`` with
    a priority other than URGENT and NORMAL, and from a carrier (see
    :func:`_stopped_in_callbacks`); the last two set ``_hot`` themselves.  A
    timeout has delay > 0, so it never adds an entry at ``now``.
H4. Only the loop writes ``env.now`` after the environment is made: it
    keeps the time in a local and, at every time advance, checks that the
    attribute equals it (RuntimeError otherwise).

The events

E1. Every event in the schedule is triggered (``_ok`` and ``_value`` set)
    and not processed; processing sets its ``_cbs`` to None.
E2. ``ev._cbs`` is ``_NOCB`` (no callback), an instance of exactly
    :class:`~dse.sim.events.Process` (the only waiter, the common case),
    another single callable (a Condition, a carrier's function, an instance
    of a subclass of Process), a list of callables, or None once processed.
    A waiting process is the callback of one event, its ``_target``; an
    interrupt takes it out of there before resuming it.
E3. ``ev._kind`` says what SimPy runs as the first callback: a condition's
    value builder (K_COND), a request's resource trigger (K_PUT, K_GET,
    K_REQUEST, K_RELEASE; S1), nothing for the other kinds.  The loop runs
    it from the kind, before the callbacks, so a process waiting on a
    request or a condition stays a single waiter.

The stores and resources

S1. A request's ``resource`` has ``put_queue`` and ``get_queue``.  A
    processed put-like request (odd kind: K_PUT, K_REQUEST) tries the head
    of the get queue (``resource._trigger_get()``), a get-like one (even
    kind: K_GET, K_RELEASE) the head of the put queue
    (``resource._trigger_put()``).  Neither does anything when its queue is
    empty, so the loop calls it only when that queue is not (a Resource's
    get queue is always empty: it has no ``_trigger_get``).
S2. Triggers and value builders schedule only into the NORMAL FIFO and do
    not read ``env.active_process``.

What the loop does differently from the rule, each the same by the above:

* the pick looks at the FIFOs' heads and the heap's head (H1-H3) and keeps
  ``now`` in a local (H4);
* a single waiting process (E2) is resumed here (``Process._resume``
  inlined) rather than called;
* ``env.active_process`` is reset only where code other than the resumed
  process could read it: before callbacks run and when the loop exits, not
  after every resume (S2);
* the trigger and the value builder run from the kind (E3, S1).
"""

from __future__ import annotations

from heapq import heappop, heappush
from typing import Any

from .events import (_NOCB, K_COND, K_PUT, NORMAL, URGENT, Event, Process,
                     _add_callback, _bad_yield)
from .exceptions import StopSimulation

__all__ = ["run_events"]


def _stopped_in_callbacks(ev: Event, cbs: list, cb: Any) -> None:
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
    (the end of ``run(until=ev)``), keep the others for when the run
    resumes, and re-raise."""
    try:
        for cb in cbs:
            cb(ev)
    except StopSimulation:
        _stopped_in_callbacks(ev, cbs, cb)
        raise


def _clock_moved(seen: Any, kept: int) -> str:
    return (f"env.now was assigned ({seen!r}, the kernel's clock is {kept}): "
            f"only the kernel may set the simulated time")


def run_events(env: Any, once: bool = False) -> None:
    """Process the events of *env* (an Environment) in key order until none
    is left, or with *once* only the next one (there must be one).  What the
    model raises (a failure nobody defused, run(until=...)'s StopSimulation)
    goes out, with ``env.events_processed`` counted and no active process."""
    queue, urgent, normal, now = env._queue, env._urgent, env._normal, env.now
    npop, nappend = normal.popleft, normal.append
    n = 0  # events processed here; added to env._processed on the way out
    k_put, k_cond, nocb, process = K_PUT, K_COND, _NOCB, Process  # locals: faster
    try:
        while True:
            # The next event: a FIFO's head unless the heap's goes first (H2, H3).
            if urgent:
                if env._hot and queue and queue[0][0] == now and queue[0][1] <= URGENT:
                    ev = heappop(queue)[3]
                else:
                    ev = urgent.popleft()
            elif normal:
                if not env._hot:
                    ev = npop()
                elif queue and queue[0][0] == now and queue[0][1] <= NORMAL:
                    ev = heappop(queue)[3]
                else:
                    env._hot = queue[0][0] == now if queue else False
                    ev = npop()
            elif queue:  # the heap's head, and time advances to it (H4)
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
            if kind >= k_put:  # SimPy's first callback, from the kind (E3, S1)
                if kind == k_cond:
                    ev._build_value(ev)
                elif kind & 1:
                    if ev.resource.get_queue:
                        ev.resource._trigger_get()
                elif ev.resource.put_queue:
                    ev.resource._trigger_put()
            if proc.__class__ is not process:
                if proc is not nocb:
                    env._active_proc = None  # a callback may read it
                    if proc.__class__ is list:
                        _run_callbacks(ev, proc)
                    else:
                        proc(ev)
                if not ev._ok and not ev._defused:
                    raise ev._value
                if once:
                    return
                continue
            # The single waiter: Process._resume(proc, ev) inlined.  No failure
            # check afterwards: a process defuses the failure it is sent.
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
                    proc._ok, proc._value = True, stop.value
                    nappend(proc)
                    ev = None  # an ended process has no target
                    break
                except BaseException as exc:
                    proc._ok, proc._defused, proc._value = False, False, exc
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
            # env.active_process stays proc until code other than a process runs.
            if once:
                return
    finally:
        env._active_proc = None
        env._processed += n
