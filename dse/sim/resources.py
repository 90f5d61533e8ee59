"""Store and Resource with SimPy's semantics, specialised for speed.

SimPy implements both on a generic base: a request joins a queue and the
*head* of that queue is tried once, at creation; when a request event is
processed it tries the head of the opposite queue (a processed get lets a
blocked putter in, a processed put feeds a waiting getter, a processed
release grants a waiting request).  Only the head is ever tried, once per
trigger, so blocked requests are served in FIFO order.  The code below does
the same steps at the same moments, inlined; the trigger on processing is run
by the event loop from the request's kind (see ``core``).  ``items`` and the
queues are deques so that FIFO pops are O(1).

Requests are plain kernel events (one class, for speed); ``StorePut``,
``StoreGet``, ``Request`` and ``Release`` are their kinds, for ``isinstance``.
"""

from __future__ import annotations

from collections import deque
from typing import Any

from .core import (_NOCB, K_GET, K_PUT, K_RELEASE, K_REQUEST, PENDING,
                   Environment, Event, Infinity, _Event, _Kind)

__all__ = ["Store", "StorePut", "StoreGet", "Resource", "Request", "Release"]


class _RequestKind(_Kind):
    """Kinds made only by their resource's methods."""

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        raise TypeError(f"{cls.__name__} events are made by {cls._maker}")


class StorePut(metaclass=_RequestKind):
    """Kind of ``Store.put(item)`` events; they trigger once ``item`` is in."""

    _code = K_PUT
    _maker = "Store.put(item)"


class StoreGet(metaclass=_RequestKind):
    """Kind of ``Store.get()`` events; their value is the item taken."""

    _code = K_GET
    _maker = "Store.get()"


class Request(metaclass=_RequestKind):
    """Kind of ``Resource.request()`` events; they trigger when granted."""

    _code = K_REQUEST
    _maker = "Resource.request()"


class Release(metaclass=_RequestKind):
    """Kind of ``Resource.release(req)`` events; they trigger at once."""

    _code = K_RELEASE
    _maker = "Resource.release(request)"


class Store:
    """FIFO store of up to *capacity* items (unbounded by default).

    ``put(item)`` and ``get()`` return events; a put waits while the store is
    full, a get while it is empty; waiting requests are served in FIFO order.
    """

    __slots__ = ("_env", "_capacity", "items", "put_queue", "get_queue", "_sched",
                 "__dict__")  # __dict__: models' own attributes, as on SimPy's

    def __init__(self, env: Environment, capacity: Any = Infinity) -> None:
        if capacity <= 0:
            raise ValueError(f'"capacity" must be > 0, got {capacity!r}')
        self._env = env
        self._capacity = capacity
        self.items: deque = deque()
        self.put_queue: deque = deque()
        self.get_queue: deque = deque()
        self._sched = env._normal.append  # == env.schedule(ev, NORMAL, 0)

    @property
    def capacity(self) -> Any:
        """Maximum number of items."""
        return self._capacity

    def put(self, item: Any) -> Event:
        """Request to put *item*; the event triggers once it is stored."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._kind = K_PUT
        ev.resource = self
        ev.item = item
        pq = self.put_queue
        if pq:
            ev._value = PENDING
            pq.append(ev)
            self._trigger_put()
        elif len(self.items) < self._capacity:
            self.items.append(item)
            ev._ok = True
            ev._value = None
            self._sched(ev)
        else:
            ev._value = PENDING
            pq.append(ev)
        return ev

    def get(self) -> Event:
        """Request the oldest item; the event's value is the item."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._kind = K_GET
        ev.resource = self
        gq = self.get_queue
        if gq:
            ev._value = PENDING
            gq.append(ev)
            self._trigger_get()
        elif self.items:
            ev._ok = True
            ev._value = self.items.popleft()
            self._sched(ev)
        else:
            ev._value = PENDING
            gq.append(ev)
        return ev

    def _trigger_put(self) -> None:
        """SimPy's _trigger_put: try the head of the put queue, once."""
        pq = self.put_queue
        if pq and len(self.items) < self._capacity:
            ev = pq.popleft()
            self.items.append(ev.item)
            ev._ok = True
            ev._value = None
            self._sched(ev)

    def _trigger_get(self) -> None:
        """SimPy's _trigger_get: try the head of the get queue, once."""
        gq = self.get_queue
        if gq and self.items:
            ev = gq.popleft()
            ev._ok = True
            ev._value = self.items.popleft()
            self._sched(ev)


class Resource:
    """*capacity* usage slots shared by processes, granted in FIFO order.

    ``with res.request() as req: yield req`` holds a slot for the block.
    """

    __slots__ = ("_env", "_capacity", "users", "put_queue", "get_queue", "_sched",
                 "__dict__")

    def __init__(self, env: Environment, capacity: int = 1) -> None:
        if capacity <= 0:
            raise ValueError(f'"capacity" must be > 0, got {capacity!r}')
        self._env = env
        self._capacity = capacity
        self.users: list = []
        self.put_queue: deque = deque()
        self.get_queue: deque = deque()
        self._sched = env._normal.append

    @property
    def capacity(self) -> int:
        """Number of slots."""
        return self._capacity

    @property
    def queue(self) -> deque:
        """Pending requests, oldest first."""
        return self.put_queue

    @property
    def count(self) -> int:
        """Number of slots in use."""
        return len(self.users)

    def request(self) -> Event:
        """Ask for a slot; the event triggers when it is granted."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._value = PENDING
        ev._kind = K_REQUEST
        ev.resource = self
        pq = self.put_queue
        if not pq and len(self.users) < self._capacity:
            # Joining the empty queue and being granted as its head, inlined.
            self.users.append(ev)
            ev.usage_since = env.now
            ev._ok = True
            ev._value = None
            self._sched(ev)
        else:
            ev.usage_since = None
            pq.append(ev)
            self._trigger_put()
        return ev

    def release(self, request: Event) -> Event:
        """Give back *request*'s slot (a no-op if it holds none)."""
        ev = _Event()
        ev.env = env = self._env
        ev.proc = env._active_proc
        ev._cbs = _NOCB
        ev._value = PENDING
        ev._kind = K_RELEASE
        ev.resource = self
        ev.item = request
        if self.get_queue:
            self.get_queue.append(ev)
            self._trigger_get()
        else:  # joining the empty queue and done as its head, inlined
            try:
                self.users.remove(request)
            except ValueError:
                pass  # releasing twice, or a request never granted: allowed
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

    def _trigger_get(self) -> None:
        """Perform the oldest pending release (always succeeds)."""
        gq = self.get_queue
        if gq:
            ev = gq.popleft()
            try:
                self.users.remove(ev.item)
            except ValueError:
                pass  # releasing twice, or a request never granted: allowed
            ev._ok = True
            ev._value = None
            self._sched(ev)
