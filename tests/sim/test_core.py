"""The environment of dse.sim on its own (dse/sim/core.py): the integer
time base, run / step / peek, schedule() and its priorities, and the count
of processed events."""

from __future__ import annotations

import numpy as np
import pytest

from dse import sim
from dse.sim import EmptySchedule, Environment, Resource, Store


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
