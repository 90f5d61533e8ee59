"""What dse.sim's speed-ups of issue 16 (part 2) must keep; SimPy's behaviour is the
reference wherever both kernels have it (``m`` is the kernel module)."""

from __future__ import annotations

import pytest

simpy = pytest.importorskip("simpy")

from dse import sim  # noqa: E402

KERNELS = pytest.mark.parametrize("m", [simpy, sim], ids=["simpy", "dse.sim"])


# env.now is a plain slot in dse.sim (a property read cost ~10x more); the kernel
# alone sets it, and the loop refuses a clock that something else moved.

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


# env.active_process is no longer reset after every resume: it must still be None
# whenever code other than a process runs (callbacks, after run()), as in SimPy.

@KERNELS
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


@KERNELS
def test_active_process_is_none_after_a_failure_leaves_run(m):
    env = m.Environment()

    def p():
        yield env.timeout(1)
        raise KeyError("boom")

    env.process(p())
    with pytest.raises(KeyError):
        env.run()
    assert env.active_process is None


@KERNELS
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
