"""Unit tests of the dse.sim event kernel on its own (no SimPy needed).

The cross-check against SimPy is in test_sim_vs_simpy.py; these tests pin
the API, the time-base rule, the error messages and the resource rules.
"""

from __future__ import annotations

import numpy as np
import pytest

from dse import sim
from dse.sim import (EmptySchedule, Environment, Event, Interrupt, Resource,
                     Store, Timeout)


def drain(env):
    """Run *env* with step() only; return the number of steps."""
    n = 0
    while True:
        try:
            env.step()
        except EmptySchedule:
            return n
        n += 1


# ------------------------------------------------------------ time base

def test_initial_time_and_now():
    env = Environment(initial_time=100)
    assert env.now == 100
    env.timeout(5)
    env.run()
    assert env.now == 105 and isinstance(env.now, int)


@pytest.mark.parametrize("bad", [1.5, 5.0, -1, True, "3", None])
def test_timeout_delay_must_be_non_negative_int(bad):
    env = Environment()
    with pytest.raises(ValueError, match="delay must be a non-negative int"):
        env.timeout(bad)


def test_timeout_accepts_numpy_ints_and_zero():
    env = Environment()
    env.timeout(np.int64(7))
    env.timeout(0)
    env.run()
    assert env.now == 7 and type(env.now) is int


def test_initial_time_must_be_int():
    with pytest.raises(ValueError):
        Environment(initial_time=0.5)


def test_schedule_validates_delay():
    env = Environment()
    with pytest.raises(ValueError):
        env.schedule(env.event(), delay=-2)


# ------------------------------------------------------------ run / step / peek

def test_run_until_in_the_past_is_a_value_error():
    env = Environment()
    env.timeout(10)
    env.run(until=5)
    with pytest.raises(ValueError, match=r"run\(until=3\) must be later than .*now=5"):
        env.run(until=3)
    with pytest.raises(ValueError):
        env.run(until=5)
    with pytest.raises(ValueError):
        env.run(until=7.5)


def test_run_until_time_leaves_events_at_that_time():
    env = Environment()
    seen = []

    def p():
        for _ in range(4):
            yield env.timeout(5)
            seen.append(env.now)

    env.process(p())
    env.run(until=10)
    assert env.now == 10 and seen == [5]
    assert env.peek() == 10
    env.run()
    assert seen == [5, 10, 15, 20]


def test_run_until_event_returns_value_and_errors():
    env = Environment()
    done = env.event()

    def p():
        yield env.timeout(3)
        done.succeed("ok")

    env.process(p())
    assert env.run(until=done) == "ok" and env.now == 3
    assert env.run(until=done) == "ok"  # already processed
    never = env.event()
    with pytest.raises(RuntimeError, match="No scheduled events left"):
        env.run(until=never)


def test_step_peek_and_empty_schedule():
    env = Environment()
    assert env.peek() == sim.Infinity
    with pytest.raises(EmptySchedule):
        env.step()
    env.timeout(4)
    env.timeout(2)
    assert env.peek() == 2
    env.step()
    assert env.now == 2 and env.peek() == 4
    env.step()
    assert env.now == 4 and env.events_processed == 2


def test_events_processed_same_by_run_and_by_step():
    def build():
        env = Environment()
        st = Store(env, capacity=1)

        def a():
            for i in range(20):
                yield st.put(i)

        def b():
            for _ in range(20):
                yield st.get()
                yield env.timeout(1)

        env.process(a())
        env.process(b())
        return env

    e1, e2 = build(), build()
    e1.run()
    steps = drain(e2)
    assert e1.events_processed == e2.events_processed == steps
    assert e1.now == e2.now == 20


def test_schedule_priorities_and_order():
    env = Environment()
    order = []
    evs = {}
    for name, prio, delay in [("n1", 1, 0), ("u1", 0, 0), ("late", 1, 3),
                              ("n2", 1, 0), ("u2", 0, 0), ("low", 2, 0), ("first", -1, 0)]:
        ev = evs[name] = env.event()
        ev._ok, ev._value = True, name  # triggered by hand, as SimPy's schedule() allows
        ev.callbacks.append(lambda e: order.append((env.now, e.value)))
        env.schedule(ev, prio, delay)
    env.run()
    assert order == [(0, "first"), (0, "u1"), (0, "u2"), (0, "n1"), (0, "n2"),
                     (0, "low"), (3, "late")]


def test_identical_runs_identical_timelines():
    def model():
        env = Environment()
        log = []
        res = Resource(env, capacity=2)

        def user(i):
            yield env.timeout(i % 3)
            with res.request() as req:
                yield req
                log.append((env.now, i))
                yield env.timeout(2)

        for i in range(12):
            env.process(user(i))
        env.run()
        return log

    assert model() == model()


# ------------------------------------------------------------ events

def test_event_states_and_values():
    env = Environment()
    ev = env.event()
    assert not ev.triggered and not ev.processed
    with pytest.raises(AttributeError):
        ev.value
    with pytest.raises(AttributeError):
        ev.ok
    ev.succeed(42)
    assert ev.triggered and not ev.processed and ev.ok and ev.value == 42
    with pytest.raises(RuntimeError, match="already been triggered"):
        ev.succeed()
    with pytest.raises(RuntimeError):
        ev.fail(ValueError())
    env.run()
    assert ev.processed and ev.callbacks is None


def test_fail_needs_an_exception():
    env = Environment()
    with pytest.raises(TypeError):
        env.event().fail("not an exception")


def test_callbacks_run_in_order_with_waiting_processes():
    env = Environment()
    ev = env.event()
    order = []
    ev.callbacks.append(lambda e: order.append("cb1"))

    def p(name):
        v = yield ev
        order.append(f"{name}:{v}")

    env.process(p("a"))
    env.process(p("b"))
    env.run()  # both wait
    ev.callbacks.append(lambda e: order.append("cb2"))
    ev.succeed("x")
    env.run()
    assert order == ["cb1", "a:x", "b:x", "cb2"]


def test_callbacks_of_single_waiter_visible_as_list():
    env = Environment()
    ev = env.event()

    def p():
        yield ev

    proc = env.process(p())
    env.run()
    assert ev.callbacks == [proc]  # a process is its own callback
    assert proc.target is ev


def test_unhandled_failed_event_raises_out_of_run():
    env = Environment()
    env.event().fail(KeyError("nobody waits"))
    with pytest.raises(KeyError):
        env.run()


def test_defused_failure_does_not_raise():
    env = Environment()
    ev = env.event()
    ev.fail(KeyError("x"))
    ev.defused = True
    env.run()
    assert ev.defused and not ev.ok


def test_kinds_are_isinstance_checkable():
    env = Environment()
    t = env.timeout(1)
    st = Store(env)
    assert isinstance(t, Timeout) and isinstance(t, Event)
    assert not isinstance(env.event(), Timeout)
    assert isinstance(st.put(1), sim.StorePut) and isinstance(st.get(), sim.StoreGet)
    assert isinstance(Timeout(env, 3, "v"), Timeout)
    assert "Timeout" in repr(t)
    with pytest.raises(TypeError, match="Store.put"):
        sim.StorePut(st, 1)


# ------------------------------------------------------------ processes

def test_process_value_is_alive_and_target():
    env = Environment()

    def child():
        yield env.timeout(2)
        return "result"

    def parent():
        v = yield env.process(child())
        return v * 2

    p = env.process(parent())
    assert p.is_alive and p.name == "parent"
    env.run()
    assert not p.is_alive and p.value == "resultresult" and p.ok
    assert p.target is None


def test_process_exception_propagates_out_of_run():
    env = Environment()

    def bad():
        yield env.timeout(1)
        raise ZeroDivisionError("boom")

    p = env.process(bad())
    with pytest.raises(ZeroDivisionError, match="boom"):
        env.run()
    assert not p.is_alive and not p.ok


def test_failed_event_raises_inside_generator():
    env = Environment()
    ev = env.event()
    got = []

    def victim():
        try:
            yield ev
        except ValueError as e:
            got.append(str(e))

    env.process(victim())
    ev.fail(ValueError("bad"))
    env.run()
    assert got == ["bad"]


@pytest.mark.parametrize("bad", [5, None, "event", [1]])
def test_yielding_a_non_event_names_it(bad):
    env = Environment()

    def p():
        yield env.timeout(1)
        yield bad

    env.process(p())
    with pytest.raises(RuntimeError, match=r"process 'p' yielded .* may only yield events") as ei:
        env.run()
    assert repr(bad) in str(ei.value)


def test_yielding_a_non_event_by_step_too():
    env = Environment()

    def p():
        yield 3

    env.process(p())
    with pytest.raises(RuntimeError, match="yielded 3"):
        drain(env)


def test_process_needs_a_generator():
    env = Environment()
    with pytest.raises(ValueError, match="not a generator"):
        env.process(lambda: None)


def test_interrupt():
    env = Environment()
    log = []

    def sleeper():
        try:
            yield env.timeout(10)
        except Interrupt as i:
            log.append((env.now, i.cause))

    p = env.process(sleeper())

    def waker():
        yield env.timeout(3)
        p.interrupt("now")

    env.process(waker())
    env.run()
    assert log == [(3, "now")] and env.now == 10
    with pytest.raises(RuntimeError, match="terminated"):
        p.interrupt()


def test_active_process():
    env = Environment()
    seen = []

    def p():
        seen.append(env.active_process)
        yield env.timeout(1)
        seen.append(env.active_process)

    proc = env.process(p())
    env.run()
    assert seen == [proc, proc] and env.active_process is None


def test_conditions():
    env = Environment()
    out = []

    def p():
        a, b = env.timeout(1, "a"), env.timeout(3, "b")
        r = yield env.all_of([a, b])
        out.append((env.now, r[a], r[b]))
        c, d = env.timeout(5, "c"), env.timeout(2, "d")
        r = yield c | d
        out.append((env.now, d in r, c in r, r.todict()[d]))

    env.process(p())
    env.run()
    assert out == [(3, "a", "b"), (5, True, False, "d")]


# ------------------------------------------------------------ Store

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


# ------------------------------------------------------------ benchmark helper

def test_compare_kernels_counts_equal_events():
    pytest.importorskip("simpy")
    from dse.bench.kernel import compare_kernels

    r = compare_kernels(n_jobs=50, stages=3, repeats=1)
    assert r["simpy"]["events"] == r["dse.sim"]["events"] > 0
    assert r["simpy"]["end_time"] == r["dse.sim"]["end_time"]
    assert r["ratio"] > 0  # no assertion on speed: that is for benchmarks


def test_bench_rows_check_agreement_and_take_medians():
    pytest.importorskip("simpy")
    from dse.bench.kernel import _alternate, _row, bench_machine

    row = bench_machine(repeats=2, width=16)
    assert row["runs"] == 2 and row["simpy_s"] > 0 and row["dse_sim_s"] > 0
    a, b = _alternate(lambda: (3.0, "x"), lambda: (1.0, "x"), 3)
    assert _row("m", a, b, "out")["ratio"] == 3.0
    with pytest.raises(RuntimeError, match="disagree on out"):
        _row("m", [(1.0, "x")], [(1.0, "y")], "out")
