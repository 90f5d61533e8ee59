"""SimPy behaviours that the kernel's shortcuts could miss (the list in
docs/event-kernel.md, "Conformance"): each test runs on both kernels
(``m``, the kernel module), so the expected values are SimPy's."""

from __future__ import annotations

import pytest


# 1. run(until=ev) with ev a request event must not run the request's
#    resource trigger again when the next run() processes ev's remaining
#    callbacks.

def test_run_until_store_put_then_run_keeps_getter_order(m):
    env = m.Environment()
    store = m.Store(env)
    log = []

    def getter(name):
        item = yield store.get()
        log.append(f"{name} {item}")
        yield env.timeout(0)
        log.append(f"{name} later")

    env.process(getter("G1"))
    env.process(getter("G2"))
    env.run(until=1)
    put = store.put("a")
    env.run(until=put)
    store.put("b")
    env.run()
    assert log == ["G1 a", "G1 later", "G2 b", "G2 later"]


def test_run_until_store_get_then_run_keeps_putter_order(m):
    env = m.Environment()
    store = m.Store(env, capacity=1)
    log = []

    def putter(name, item):
        yield store.put(item)
        log.append((env.now, f"{name} put {item}"))
        yield env.timeout(0)
        log.append((env.now, f"{name} later"))

    store.put("x")  # full
    env.process(putter("P1", "a"))
    env.process(putter("P2", "b"))
    env.run(until=1)
    get = store.get()
    assert env.run(until=get) == "x"
    get2 = store.get()
    env.run()
    log.append((env.now, f"{get.value} {get2.value} {list(store.items)}"))
    assert log == [(1, "P1 put a"), (1, "P1 later"), (1, "P2 put b"),
                   (1, "P2 later"), (1, "x a ['b']")]


def test_run_until_release_then_run_keeps_grant_order(m):
    env = m.Environment()
    res = m.Resource(env, capacity=2)
    log = []

    def user(name, hold):
        with res.request() as req:
            yield req
            log.append((env.now, f"{name} granted"))
            yield env.timeout(0)
            log.append((env.now, f"{name} later"))
            yield env.timeout(hold)
        log.append((env.now, f"{name} done"))

    h1, h2 = res.request(), res.request()
    env.run(until=h2)
    for k in range(3):
        env.process(user(f"U{k}", 2))
    env.run(until=1)
    r1 = res.release(h1)
    env.run(until=r1)
    res.release(h2)
    env.run()
    assert log == [(1, "U0 granted"), (1, "U0 later"), (1, "U1 granted"),
                   (1, "U1 later"), (3, "U0 done"), (3, "U1 done"),
                   (3, "U2 granted"), (3, "U2 later"), (5, "U2 done")]


def test_run_until_event_with_later_callbacks_and_failure(m):
    """The callbacks after the stop run, in order, when the run resumes; a
    failed until event raises out of run(); processed only after resuming."""
    env = m.Environment()
    ev = env.event()
    log = []
    ev.callbacks.append(lambda e: log.append("first"))

    def waiter():
        v = yield ev
        log.append(f"waiter {v}")

    env.process(waiter())  # starts inside run(), after the stop callback
    ev.succeed("v")
    assert env.run(until=ev) == "v"
    ev.callbacks.append(lambda e: log.append("added"))
    assert not ev.processed and log == ["first"]
    env.run()
    assert ev.processed and log == ["first", "waiter v", "added"]

    bad = env.event()
    bad.fail(KeyError("k"))
    with pytest.raises(KeyError):
        env.run(until=bad)


# 2. proc.target, read by the process itself, is the event it was resumed by
#    (the loop sets it at every inline resume).

def test_target_seen_by_the_process_itself(m):
    env = m.Environment()
    store = m.Store(env)
    seen = []

    def p():
        me = env.active_process
        t = env.timeout(3)
        yield t
        seen.append(me.target is t)
        store.put(1)
        g = store.get()
        yield g
        seen.append(me.target is g)
        t2 = env.timeout(2)
        yield t2
        seen.append(me.target is t2)

    proc = env.process(p())
    env.run()
    assert seen == [True, True, True]
    assert proc.target is None


# 3. A subclass of Process runs.

def test_process_subclass(m):
    env = m.Environment()
    log = []

    class Car(m.Process):
        def __init__(self, env, name):
            self.label = name
            super().__init__(env, self.drive(env))

        def drive(self, env):
            yield env.timeout(2)
            log.append((env.now, self.label))
            yield env.timeout(1)
            return self.label.upper()

    def watcher(car):
        v = yield car
        log.append((env.now, f"watched {v}"))

    cars = [Car(env, "a"), Car(env, "b")]
    env.process(watcher(cars[0]))
    env.run()
    assert log == [(2, "a"), (2, "b"), (3, "watched A")]
    assert [c.value for c in cars] == ["A", "B"]


# 4. Requests and store events know the process that made them.

def test_requests_have_proc(m):
    env = m.Environment()
    store = m.Store(env)
    res = m.Resource(env)
    got = {}

    def p():
        me = env.active_process
        req = res.request()
        put = store.put(1)
        get = store.get()
        yield req
        rel = res.release(req)
        got.update(req=req.proc is me, put=put.proc is me, get=get.proc is me,
                   rel=rel.proc is me)
        yield rel

    env.process(p())
    outside = store.put(2)
    env.run()
    assert got == {"req": True, "put": True, "get": True, "rel": True}
    assert outside.proc is None


# 5. Models may set their own attributes on the kernel's objects.

def test_user_attributes(m):
    env = m.Environment()
    env.label = "env"
    ev = env.event()
    ev.note = 1
    t = env.timeout(1)
    t.note = 2
    store = m.Store(env)
    store.name = "s"
    res = m.Resource(env)
    res.name = "r"
    req = res.request()
    req.tag = "q"
    put = store.put(1)
    put.tag = "p"

    def p():
        yield env.timeout(1)

    proc = env.process(p())
    proc.role = "worker"
    env.run()
    assert (env.label, ev.note, t.note, store.name, res.name, req.tag, put.tag,
            proc.role) == ("env", 1, 2, "s", "r", "q", "p", "worker")


# 6. str(Interrupt(cause)) is SimPy's.

def test_interrupt_str_and_cause(m):
    assert str(m.Interrupt("boom")) == "Interrupt('boom')"
    assert str(m.Interrupt(None)) == "Interrupt(None)"
    assert m.Interrupt(3).cause == 3
    env = m.Environment()
    seen = []

    def victim():
        try:
            yield env.timeout(5)
        except m.Interrupt as i:
            seen.append((env.now, str(i), i.cause))

    def killer(v):
        yield env.timeout(2)
        v.interrupt(("why", 1))

    v = env.process(victim())
    env.process(killer(v))
    env.run()
    assert seen == [(2, "Interrupt(('why', 1))", ("why", 1))]
