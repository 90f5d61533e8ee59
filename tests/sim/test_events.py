"""Events, processes and conditions of dse.sim on their own
(dse/sim/events.py): states and values, callbacks, failures, event kinds,
processes and their errors, interrupts and conditions."""

from __future__ import annotations

import pytest

from dse import sim
from dse.sim import Environment, Event, Interrupt, Store, Timeout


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


def test_process_exception_propagates_out_of_run(m):
    env = m.Environment()

    def bad():
        yield env.timeout(3)
        raise ZeroDivisionError("boom")

    p = env.process(bad())
    with pytest.raises(ZeroDivisionError, match="boom"):
        env.run()
    assert env.now == 3 and not p.is_alive and not p.ok
    assert env.active_process is None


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
        while True:
            env.step()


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
