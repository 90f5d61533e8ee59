"""Store and Resource with SimPy's semantics (``simpy.resources``).

SimPy builds both on one rule: a request joins its queue, and the *head* of a
queue is tried once at a time -- when a request joins, and when a request of
the other side is processed (a processed get lets the oldest blocked putter
in, a processed put feeds the oldest waiting getter, a processed release
grants the oldest waiting request).  Only the head is tried, so waiting
requests are served in FIFO order.

Here that rule is each resource's ``_trigger_put`` and ``_trigger_get``: the
event loop (:mod:`dse.sim.loop`) calls the one due when it processes a
request (its invariant S1), ``put()``, ``get()`` and ``request()`` call
theirs when the new request joins behind others.  A request that finds its
queue empty and can be served is served at once, without joining it (the
same step: it would be the head).  ``items`` and the queues are deques, so
that FIFO pops are O(1).

Requests are kernel events (the one event class of :mod:`dse.sim.events`);
``StorePut``, ``StoreGet``, ``Request`` and ``Release`` are their kinds, for
``isinstance``.
"""

from __future__ import annotations

from collections import deque
from typing import Any

from .core import Environment, Infinity
from .events import (_NOCB, K_GET, K_PUT, K_RELEASE, K_REQUEST, PENDING,
                     Event, _Event, _Kind)

__all__ = ["Store", "StorePut", "StoreGet", "Resource", "Request", "Release"]


class _RequestKind(_Kind):
    """Kinds made only by their resource's methods: calling one raises
    TypeError naming the method."""

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        raise TypeError(f"{cls.__name__} events are made by {cls._maker}")


def _request_kind(name: str, code: int, maker: str, doc: str) -> type:
    return _RequestKind(name, (), {"_code": code, "_maker": maker, "__doc__": doc,
                                   "__module__": __name__})


StorePut = _request_kind("StorePut", K_PUT, "Store.put(item)",
                         "Kind of ``Store.put(item)`` events; they trigger once ``item`` is in.")
StoreGet = _request_kind("StoreGet", K_GET, "Store.get()",
                         "Kind of ``Store.get()`` events; their value is the item taken.")
Request = _request_kind("Request", K_REQUEST, "Resource.request()",
                        "Kind of ``Resource.request()`` events; they trigger when granted.")
Release = _request_kind("Release", K_RELEASE, "Resource.release(request)",
                        "Kind of ``Resource.release(request)`` events; they trigger at once.")


class _BaseResource:
    """What Store and Resource share (SimPy's ``BaseResource``): the
    environment, a capacity (ValueError unless > 0), the queues of waiting
    put-like and get-like requests, and scheduling in the NORMAL FIFO."""

    __slots__ = ("_env", "_capacity", "put_queue", "get_queue", "_sched",
                 "__dict__")  # __dict__: models' own attributes, as on SimPy's

    def __init__(self, env: Environment, capacity: Any) -> None:
        if capacity <= 0:
            raise ValueError(f'"capacity" must be > 0, got {capacity!r}')
        self._env = env
        self._capacity = capacity
        self.put_queue: deque = deque()
        self.get_queue: deque = deque()
        self._sched = env._normal.append  # == env.schedule(ev, NORMAL, 0)

    @property
    def capacity(self) -> Any:
        """Maximum number of items (Store) or of users (Resource)."""
        return self._capacity


class Store(_BaseResource):
    """FIFO store of up to *capacity* items (default unbounded; ValueError
    unless > 0).

    ``put(item)`` and ``get()`` return events: a put waits while the store
    is full, a get while it is empty, and waiting requests are served in
    FIFO order.  ``items``, ``put_queue`` and ``get_queue`` are deques, oldest
    first.
    """

    __slots__ = ("items",)

    def __init__(self, env: Environment, capacity: Any = Infinity) -> None:
        _BaseResource.__init__(self, env, capacity)
        self.items: deque = deque()

    def put(self, item: Any) -> Event:
        """Request to put *item*; return the event, which triggers (value
        None) once the item is in the store."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._kind = K_PUT
        ev.resource = self
        ev.item = item
        pq = self.put_queue
        if not pq and len(self.items) < self._capacity:
            self.items.append(item)
            ev._ok = True
            ev._value = None
            self._sched(ev)
        else:
            ev._value = PENDING
            pq.append(ev)
            if len(self.items) < self._capacity:
                self._trigger_put()
        return ev

    def get(self) -> Event:
        """Request the oldest item; return the event, whose value is the
        item once taken."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._kind = K_GET
        ev.resource = self
        gq = self.get_queue
        if not gq and self.items:
            ev._ok = True
            ev._value = self.items.popleft()
            self._sched(ev)
        else:
            ev._value = PENDING
            gq.append(ev)
            if self.items:
                self._trigger_get()
        return ev

    def _trigger_put(self) -> None:
        """Try the head of the put queue, once: store its item if there is
        room, and trigger it."""
        pq = self.put_queue
        if pq and len(self.items) < self._capacity:
            ev = pq.popleft()
            self.items.append(ev.item)
            ev._ok = True
            ev._value = None
            self._sched(ev)

    def _trigger_get(self) -> None:
        """Try the head of the get queue, once: give it the oldest item if
        there is one, and trigger it."""
        gq = self.get_queue
        if gq and self.items:
            ev = gq.popleft()
            ev._ok = True
            ev._value = self.items.popleft()
            self._sched(ev)


class Resource(_BaseResource):
    """*capacity* usage slots (default 1; ValueError unless > 0) shared by
    processes, granted in FIFO order.

    ``with res.request() as req: yield req`` holds a slot for the block;
    ``res.release(req)`` gives it back explicitly.  ``users`` lists the
    granted requests, ``queue`` (``put_queue``) the waiting ones, oldest
    first.  A release is done at once, so ``get_queue`` (SimPy's queue of
    releases) is always empty.
    """

    __slots__ = ("users",)

    def __init__(self, env: Environment, capacity: int = 1) -> None:
        _BaseResource.__init__(self, env, capacity)
        self.users: list = []

    @property
    def queue(self) -> deque:
        """Pending requests, oldest first."""
        return self.put_queue

    @property
    def count(self) -> int:
        """Number of slots in use."""
        return len(self.users)

    def request(self) -> Event:
        """Ask for a slot; return the event, which triggers (value None)
        when the slot is granted; its ``usage_since`` is the grant time."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._value = PENDING
        ev._kind = K_REQUEST
        ev.resource = self
        pq = self.put_queue
        if not pq and len(self.users) < self._capacity:
            self.users.append(ev)
            ev.usage_since = env.now
            ev._ok = True
            ev._value = None
            self._sched(ev)
        else:
            ev.usage_since = None
            pq.append(ev)
            if len(self.users) < self._capacity:
                self._trigger_put()
        return ev

    def release(self, request: Event) -> Event:
        """Give back *request*'s slot (a no-op if it holds none: released
        twice, or never granted); return the release event, triggered at
        once.  Processing it grants the oldest waiting request."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._kind = K_RELEASE
        ev.resource = self
        ev.item = request
        try:
            self.users.remove(request)
        except ValueError:
            pass
        ev._ok = True
        ev._value = None
        self._sched(ev)
        return ev

    def _trigger_put(self) -> None:
        """Grant the oldest waiting request if a slot is free."""
        pq = self.put_queue
        if pq and len(self.users) < self._capacity:
            ev = pq.popleft()
            self.users.append(ev)
            ev.usage_since = self._env.now
            ev._ok = True
            ev._value = None
            self._sched(ev)
