"""Store and Resource with SimPy's semantics, specialised for speed.

SimPy implements both on a generic base: a request joins a queue, the
*head* of the queue is tried once at creation, and when a request event is
processed it tries the head of the opposite queue (a processed get lets a
blocked putter in, a processed put feeds a waiting getter, a processed
release grants a waiting request).  Only the head is ever tried, once per
trigger, so a blocked request waits its FIFO turn.  The code below performs
the same steps at the same moments, inlined, which is why the timelines are
identical; ``items`` and the queues are deques so that FIFO pops are O(1).
"""

from __future__ import annotations

from collections import deque
from typing import Any, Optional

from .core import _NOCB, PENDING, Environment, Event, Infinity

__all__ = ["Store", "StorePut", "StoreGet", "Resource", "Request", "Release"]

_new = object.__new__


class StorePut(Event):
    """Request to put ``item`` into a :class:`Store`; triggers once it is in."""

    __slots__ = ("resource", "item")
    _side = 1  # when processed: the store's _trigger_get() (see core.Event)

    def __enter__(self) -> "StorePut":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.cancel()

    def cancel(self) -> None:
        """Withdraw the request if it has not been granted yet."""
        if self._value is PENDING:
            self.resource.put_queue.remove(self)


class StoreGet(Event):
    """Request to take the oldest item of a :class:`Store`; its value is the item."""

    __slots__ = ("resource",)
    _side = 2  # when processed: the store's _trigger_put()

    def __enter__(self) -> "StoreGet":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.cancel()

    def cancel(self) -> None:
        """Withdraw the request if it has not been granted yet."""
        if self._value is PENDING:
            self.resource.get_queue.remove(self)


class Store:
    """FIFO store of up to *capacity* items (unbounded by default).

    ``put(item)`` and ``get()`` return events; a put blocks while the store is
    full, a get while it is empty, and waiting requests are served in FIFO
    order.
    """

    __slots__ = ("_env", "_capacity", "items", "put_queue", "get_queue",
                 "_sched")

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

    def put(self, item: Any) -> StorePut:
        """Request to put *item*; the event triggers once it is stored."""
        ev = _new(StorePut)
        ev.env = self._env
        ev._cbs = _NOCB
        ev._value = PENDING
        ev.resource = self
        ev.item = item
        if self.put_queue:
            self.put_queue.append(ev)
            self._trigger_put()
        elif len(self.items) < self._capacity:
            self.items.append(item)
            ev._ok = True
            ev._value = None
            self._sched(ev)
        else:
            self.put_queue.append(ev)
        return ev

    def get(self) -> StoreGet:
        """Request the oldest item; the event's value is the item."""
        ev = _new(StoreGet)
        ev.env = self._env
        ev._cbs = _NOCB
        ev._value = PENDING
        ev.resource = self
        if self.get_queue:
            self.get_queue.append(ev)
            self._trigger_get()
        elif self.items:
            ev._ok = True
            ev._value = self.items.popleft()
            self._sched(ev)
        else:
            self.get_queue.append(ev)
        return ev

    def _trigger_put(self, event: Optional[Event] = None) -> None:
        # SimPy's _trigger_put: try the head of the put queue, once.
        pq = self.put_queue
        if pq and len(self.items) < self._capacity:
            ev = pq.popleft()
            self.items.append(ev.item)
            ev._ok = True
            ev._value = None
            self._sched(ev)

    def _trigger_get(self, event: Optional[Event] = None) -> None:
        # SimPy's _trigger_get: try the head of the get queue, once.
        gq = self.get_queue
        if gq and self.items:
            ev = gq.popleft()
            ev._ok = True
            ev._value = self.items.popleft()
            self._sched(ev)




class Request(Event):
    """Request for a slot of a :class:`Resource`; triggers when granted.

    As a context manager (``with res.request() as req: yield req``) it is
    cancelled or released when the block exits.
    """

    __slots__ = ("resource", "usage_since")
    _side = 1  # when processed: the resource's _trigger_get()

    def __enter__(self) -> "Request":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.cancel()
        # Like SimPy: do not release during generator clean-up.
        if exc_type is not GeneratorExit:
            self.resource.release(self)

    def cancel(self) -> None:
        """Withdraw the request if it has not been granted yet."""
        if self._value is PENDING:
            self.resource.put_queue.remove(self)


class Release(Event):
    """Release of a :class:`Request`'s slot; triggers at once."""

    __slots__ = ("resource", "request")
    _side = 2  # when processed: the resource's _trigger_put()


class Resource:
    """*capacity* usage slots shared by processes, granted in FIFO order."""

    __slots__ = ("_env", "_capacity", "users", "put_queue", "get_queue",
                 "_sched")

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

    def request(self) -> Request:
        """Ask for a slot; the event triggers when it is granted."""
        ev = _new(Request)
        ev.env = self._env
        ev._cbs = _NOCB
        ev._value = PENDING
        ev.resource = self
        ev.usage_since = None
        self.put_queue.append(ev)
        self._trigger_put()
        return ev

    def release(self, request: Request) -> Release:
        """Give back *request*'s slot (a no-op if it holds none)."""
        ev = _new(Release)
        ev.env = self._env
        ev._cbs = _NOCB
        ev._value = PENDING
        ev.resource = self
        ev.request = request
        self.get_queue.append(ev)
        self._trigger_get()
        return ev

    def _trigger_put(self, event: Optional[Event] = None) -> None:
        pq = self.put_queue
        if pq and len(self.users) < self._capacity:
            ev = pq.popleft()
            self.users.append(ev)
            ev.usage_since = self._env._now
            ev._ok = True
            ev._value = None
            self._sched(ev)

    def _trigger_get(self, event: Optional[Event] = None) -> None:
        gq = self.get_queue
        if gq:
            ev = gq.popleft()
            try:
                self.users.remove(ev.request)
            except ValueError:
                pass  # releasing twice or a request never granted: allowed
            ev._ok = True
            ev._value = None
            self._sched(ev)


