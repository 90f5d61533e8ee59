"""What the event loop's shortcuts (dse/sim/loop.py) must keep: the clock
it keeps in a local (H4), ``active_process`` reset only where other code
runs, and the heap's same-time flag (H3).  SimPy's behaviour is the
reference wherever both kernels have it (``m``, the kernel module)."""

from __future__ import annotations

import pytest

from dse import sim


# env.now is a plain attribute in dse.sim (a property read costs about 10x more); the
# kernel alone sets it, and the loop refuses a clock that something else moved.

def test_now_is_the_clock_at_every_step():
    env = sim.Environment(initial_time=7)
    seen = []

    def p():
        seen.append(env.now)
        yield env.timeout(3)
        seen.append(env.now)
        yield env.timeout(0)
        seen.append(env.now)

    env.process(p())
    assert env.now == 7
    env.run()
    assert seen == [7, 10, 10] and env.now == 10


def test_assigning_now_is_refused_at_the_next_time_advance():
    env = sim.Environment()

    def p():
        yield env.timeout(5)
        env.now = 1000          # not the kernel's to change
        yield env.timeout(5)

    env.process(p())
    with pytest.raises(RuntimeError, match="env.now was assigned"):
        env.run()


# The loop does not reset env.active_process after every resume: it must be None
# whenever code other than a process runs (callbacks, after run()), as in SimPy.

def test_active_process_is_none_in_callbacks_after_a_resume(m):
    env = m.Environment()
    store = m.Store(env)
    seen = []

    def callback(ev):
        seen.append(env.active_process)
        seen.append(store.put("x").proc)   # a request made outside any process

    def p():
        yield env.timeout(1)             # resumed at t=1 ...
        env.timeout(0).callbacks.append(callback)   # ... then a callback runs
        yield env.timeout(2)
        seen.append(env.active_process is proc)

    proc = env.process(p())
    env.run()
    assert seen == [None, None, True]
    assert env.active_process is None


def test_a_callback_may_interrupt_the_process_that_ran_last(m):
    env = m.Environment()
    log = []

    def victim():
        # The last process to run before the callback is this one: the callback's
        # interrupt must not count as the process interrupting itself.
        env.timeout(1).callbacks.append(lambda e: me.interrupt("cb"))
        try:
            yield env.timeout(10)
        except m.Interrupt as i:
            log.append((env.now, i.cause))

    me = env.process(victim())
    env.run()
    assert log == [(1, "cb")]


# When time advances, the loop notes once whether more heap entries share the new
# time (rather than checking at every FIFO pick): events due at the same time must
# precede what the processes woken at that time trigger, as in SimPy.

def test_same_time_timeouts_precede_what_the_first_one_triggers(m):
    env = m.Environment()
    log = []

    def waiter(name, ev):
        yield ev
        log.append((env.now, name))

    def sleeper(name, then):
        yield env.timeout(5)
        log.append((env.now, name))
        if then is not None:
            then.succeed()                       # a same-time event, scheduled at t=5
            env.process(waiter(name + "'s waiter", then))

    for name in "ABC":
        env.process(sleeper(name, env.event() if name != "C" else None))
    env.process(sleeper("D", None))
    env.run()
    assert log == [(5, "A"), (5, "B"), (5, "C"), (5, "D"),
                   (5, "A's waiter"), (5, "B's waiter")]


def test_an_exotic_same_time_schedule_still_goes_by_priority(m):
    env = m.Environment()
    log = []

    def p():
        yield env.timeout(3)
        late, early = env.event(), env.event()
        late.callbacks.append(lambda e: log.append("priority 5"))
        early.callbacks.append(lambda e: log.append("normal"))
        late._ok = early._ok = True              # triggered by hand, as schedule() wants
        late._value = early._value = None
        env.schedule(late, 5, 0)                 # heap entry at now, after NORMAL
        env.schedule(early, 1, 0)
        yield env.timeout(1)
        log.append("t=4")

    env.process(p())
    env.run()
    assert log == ["normal", "priority 5", "t=4"]
