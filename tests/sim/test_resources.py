"""Store and Resource of dse.sim (dse/sim/resources.py): FIFO service,
capacities, cancelling, counts and releases; the admission rules on both
kernels (``m``), with SimPy's results."""

from __future__ import annotations

import pytest

from dse import sim
from dse.sim import Environment, Resource, Store


def test_store_bounded_blocks_putters_in_fifo_order():
    env = Environment()
    st = Store(env, capacity=2)
    log = []
    assert st.capacity == 2

    def putter(name, n):
        for i in range(n):
            yield st.put(f"{name}{i}")
            log.append((env.now, f"put {name}{i}"))

    def getter():
        yield env.timeout(10)
        while True:
            item = yield st.get()
            log.append((env.now, f"got {item}"))
            yield env.timeout(1)

    env.process(putter("a", 3))
    env.process(putter("b", 2))
    env.process(getter())
    env.run(until=9)
    assert list(st.items) == ["a0", "b0"] and len(st.put_queue) == 2
    env.run()
    got = [lab[4:] for _, lab in log if lab.startswith("got")]
    assert got == ["a0", "b0", "a1", "b1", "a2"]
    assert st.items == type(st.items)()  # drained


def test_store_getters_served_fifo():
    env = Environment()
    st = Store(env)
    got = []

    def getter(name):
        item = yield st.get()
        got.append((name, item))

    for name in "xyz":
        env.process(getter(name))

    def putter():
        yield env.timeout(1)
        for i in range(3):
            yield st.put(i)

    env.process(putter())
    env.run()
    assert got == [("x", 0), ("y", 1), ("z", 2)]


def test_store_capacity_must_be_positive():
    with pytest.raises(ValueError):
        Store(Environment(), capacity=0)


def test_store_request_cancel():
    env = Environment()
    st = Store(env)
    g = st.get()
    assert len(st.get_queue) == 1
    g.cancel()
    assert len(st.get_queue) == 0
    st.put(1)
    env.run()
    assert list(st.items) == [1] and not g.triggered


# ------------------------------------------------------------ Resource

def test_resource_count_queue_users_and_release():
    env = Environment()
    res = Resource(env, capacity=2)
    log = []

    def user(i, hold):
        with res.request() as req:
            yield req
            log.append((env.now, i, res.count, len(res.queue)))
            yield env.timeout(hold)

    for i, hold in enumerate([3, 1, 2, 2]):
        env.process(user(i, hold))
    env.run()
    assert res.capacity == 2 and res.count == 0 and len(res.users) == 0
    # (time, user, count, queue length) as SimPy gives: all four ask at t=0.
    assert log == [(0, 0, 2, 2), (0, 1, 2, 2), (1, 2, 2, 1), (3, 3, 1, 0)]


def test_resource_explicit_release_and_usage_since():
    env = Environment()
    res = Resource(env)
    req = res.request()
    env.run()
    assert req.triggered and req.usage_since == 0 and res.users == [req]
    other = res.request()
    env.timeout(4)
    env.run()
    assert not other.triggered and list(res.queue) == [other]
    rel = res.release(req)
    assert isinstance(rel, sim.Release) and rel.request is req
    env.run()
    assert other.triggered and other.usage_since == 4 and res.users == [other]
    res.release(req)  # releasing twice is allowed, as in SimPy
    env.run()


def test_resource_capacity_must_be_positive():
    with pytest.raises(ValueError):
        Resource(Environment(), capacity=0)


# ------------------------------------------------------------ admission (both kernels)
# A request that joins others waiting has the head of its queue tried at once: the
# head is served then if it can be (here: before the event that made room is processed).

def test_a_put_behind_waiting_putters_lets_the_oldest_in_when_there_is_room(m):
    env = m.Environment()
    st = m.Store(env, capacity=1)
    st.put("a")
    p1 = st.put("b")            # waits: the store is full
    g = st.get()                # takes "a"; p1 is let in when g is processed ...
    assert g.triggered and not p1.triggered
    p2 = st.put("c")            # ... or now, when p2 joins behind it
    assert p1.triggered and not p2.triggered and list(st.items) == ["b"]
    env.run()
    assert not p2.triggered and list(st.items) == ["b"]


def test_a_get_behind_waiting_getters_serves_the_oldest_when_there_is_an_item(m):
    env = m.Environment()
    st = m.Store(env)
    g1 = st.get()               # waits: the store is empty
    st.put("x")                 # in; g1 is served when the put is processed ...
    assert not g1.triggered
    g2 = st.get()               # ... or now, when g2 joins behind it
    assert g1.triggered and g1.value == "x" and not g2.triggered
    env.run()
    assert not g2.triggered


def test_a_request_behind_waiting_ones_grants_the_oldest_when_a_slot_is_free(m):
    env = m.Environment()
    res = m.Resource(env, capacity=1)
    r1 = res.request()
    r2 = res.request()          # waits: the slot is taken
    res.release(r1)             # frees it; r2 is granted when the release is processed ...
    assert not r2.triggered
    r3 = res.request()          # ... or now, when r3 joins behind it
    assert r2.triggered and not r3.triggered and list(res.users) == [r2]
    env.run()
    assert not r3.triggered and r2.usage_since == 0
