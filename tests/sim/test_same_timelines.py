"""Cross-check dse.sim against SimPy: the same models give the same timelines.

Every model here is written once against the shared API subset, for ``m``
the ``simpy`` module or ``dse.sim``, and returns the timeline it recorded (a
list of ``(time, label)``).  Both kernels must produce identical lists;
dse.sim is also driven by ``step()`` alone, which must give the same list as
``run()``.
"""

from __future__ import annotations

import functools

import pytest

simpy = pytest.importorskip("simpy")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from dse import sim  # noqa: E402

INF = float("inf")


def _run(env, stepwise=False):
    """env.run(), or the same by env.step() calls (dse.sim only)."""
    if not stepwise:
        return env.run()
    while True:
        try:
            env.step()
        except sim.EmptySchedule:
            return None


def runs_to_end(build):
    """Make a model of ``build(m, env, log, *args)``, which sets up processes
    on a new environment and may return a function to call after the run:
    the model runs them to the end (by steps if ``stepwise``) and returns
    the log."""
    @functools.wraps(build)
    def model(m, *args, stepwise=False, **kwargs):
        env = m.Environment()
        log = []
        after = build(m, env, log, *args, **kwargs)
        _run(env, stepwise=stepwise)
        if after is not None:
            after()
        return log
    return model


def check(model, *args, **kwargs):
    """Run *model* on SimPy, on dse.sim, and on dse.sim by steps (a model
    that takes ``stepwise``); compare the timelines; return SimPy's."""
    ref = model(simpy, *args, **kwargs)
    got = model(sim, *args, **kwargs)
    assert got == ref
    if "stepwise" in model.__code__.co_varnames:
        assert model(sim, *args, stepwise=True, **kwargs) == ref
    return ref


# ---------------------------------------------------------------- models

@runs_to_end
def tandem(m, env, log, service, caps, n_jobs, servers=1, gap=0):
    """Source -> bounded stores -> stages (get, timeout, put) -> sink."""
    stores = [m.Store(env, capacity=c) for c in caps] + [m.Store(env)]

    def source():
        for j in range(n_jobs):
            if gap:
                yield env.timeout(gap)
            yield stores[0].put(j)
            log.append((env.now, f"src put {j}"))

    def stage(k, s):
        while True:
            job = yield stores[k].get()
            log.append((env.now, f"s{k}.{s} got {job}"))
            yield env.timeout(service[k])
            yield stores[k + 1].put(job)
            log.append((env.now, f"s{k}.{s} put {job} level {len(stores[k + 1].items)}"))

    def sink():
        while True:
            job = yield stores[-1].get()
            log.append((env.now, f"sink {job}"))

    env.process(source())
    for k in range(len(caps)):
        for s in range(servers):
            env.process(stage(k, s))
    env.process(sink())
    return lambda: log.append((env.now, "end"))  # after the run


@runs_to_end
def shared_resource(m, env, log, capacity, users):
    """Users (arrival, hold) compete for a Resource; ties are common."""
    res = m.Resource(env, capacity=capacity)

    def user(i, arrive, hold):
        yield env.timeout(arrive)
        log.append((env.now, f"u{i} wants"))
        with res.request() as req:
            yield req
            log.append((env.now, f"u{i} got count={res.count} queue={len(res.queue)}"))
            yield env.timeout(hold)
        log.append((env.now, f"u{i} left count={res.count} queue={len(res.queue)}"))

    def explicit(arrive):
        yield env.timeout(arrive)
        req = res.request()
        yield req
        log.append((env.now, "explicit got"))
        yield env.timeout(1)
        yield res.release(req)
        log.append((env.now, "explicit released"))

    for i, (arrive, hold) in enumerate(users):
        env.process(user(i, arrive, hold))
    env.process(explicit(1))


@runs_to_end
def signals(m, env, log):
    """Processes wait on events triggered by other processes."""
    go = env.event()
    done = [env.event() for _ in range(3)]

    def waiter(i):
        v = yield go
        log.append((env.now, f"w{i} woke with {v}"))
        yield env.timeout(i % 2)  # ties at the same time
        done[i].succeed(i * i)
        log.append((env.now, f"w{i} signalled"))

    def trigger():
        yield env.timeout(3)
        go.succeed("ping")
        log.append((env.now, "go triggered"))
        v = yield go  # triggered, not yet processed
        log.append((env.now, f"trigger saw {v}"))
        v = yield go  # processed: resumes at once
        log.append((env.now, f"trigger again {v}"))
        for ev in done:
            v = yield ev
            log.append((env.now, f"done {v}"))
        ev = env.event()
        ev.succeed("late")
        yield env.timeout(2)
        v = yield ev  # processed long ago
        log.append((env.now, f"old event {v} {ev.processed}"))

    def callback_user():
        direct = m.Event(env)  # the class, not env.event()
        env.process(waiter_on(direct))
        yield m.Timeout(env, 1, "t")
        direct.succeed("direct")
        ev = env.event()
        ev.callbacks.append(lambda e: log.append((env.now, f"callback {e.value}")))
        yield env.timeout(1)
        ev.succeed("cb")
        yield ev
        log.append((env.now, "after callback"))

    def waiter_on(ev):
        v = yield ev
        log.append((env.now, f"waiter_on got {v}"))

    for i in range(3):
        env.process(waiter(i))
    env.process(trigger())
    env.process(callback_user())


@runs_to_end
def returns(m, env, log):
    """Processes return values; parents wait on children."""

    def child(i):
        yield env.timeout(i)
        return i * 10

    def parent():
        kids = [env.process(child(i)) for i in (3, 1, 2, 0)]
        for p in kids:
            v = yield p
            log.append((env.now, f"child {v} alive={p.is_alive}"))
        v = yield env.process(child(4))
        log.append((env.now, f"late child {v}"))
        return "parent done"

    def empty():
        return 7
        yield  # pragma: no cover

    p = env.process(parent())
    q = env.process(empty())
    log.append((env.now, f"alive {p.is_alive} {q.is_alive}"))
    return lambda: log.append((env.now, f"values {p.value} {q.value} alive {p.is_alive}"))  # after the run


def until_model(m):
    """run(until=t) stops mid-way (events at t not processed); resumes."""
    env = m.Environment()
    log = []

    def ticker(name, period):
        while True:
            yield env.timeout(period)
            log.append((env.now, name))

    env.process(ticker("a", 3))
    env.process(ticker("b", 5))
    env.run(until=10)
    log.append((env.now, f"stop1 peek={env.peek()}"))
    env.run(until=11)
    log.append((env.now, "stop2"))
    ev = env.event()

    def setter():
        yield env.timeout(7)
        ev.succeed("done")

    env.process(setter())
    r = env.run(until=ev)
    log.append((env.now, f"until event -> {r}"))
    r = env.run(until=ev)  # already processed
    log.append((env.now, f"again -> {r}"))
    env.run(until=30)
    log.append((env.now, "stop3"))
    return log


def until_event_with_waiters(m):
    """Callbacks after run()'s stop callback run first when run() resumes."""
    env = m.Environment()
    log = []
    ev = env.event()

    def waiter(name):
        v = yield ev
        log.append((env.now, f"{name} got {v}"))

    def setter():
        yield env.timeout(2)
        ev.succeed("x")
        yield env.timeout(0)
        log.append((env.now, "setter after timeout(0)"))
        yield env.timeout(1)
        log.append((env.now, "setter done"))

    for name in ("w1", "w2"):
        env.process(waiter(name))
    env.process(setter())
    r = env.run(until=ev)
    log.append((env.now, f"run returned {r}"))
    env.run()
    log.append((env.now, "end"))
    return log


@runs_to_end
def shared_timeout(m, env, log):
    """Several processes wait on one timeout; a process waits on a dead one."""
    t = env.timeout(3, "t")

    def w(i):
        v = yield t
        log.append((env.now, f"w{i} {v}"))
        yield env.timeout(i)
        return i

    procs = [env.process(w(i)) for i in range(3)]

    def late():
        yield env.timeout(5)
        for p in procs:
            v = yield p  # ended and processed: resumes at once
            log.append((env.now, f"late saw {v}"))

    env.process(late())


@runs_to_end
def conditions(m, env, log):
    """all_of / any_of over timeouts and events."""

    def proc():
        t1, t2 = env.timeout(2, "a"), env.timeout(5, "b")
        r = yield env.all_of([t1, t2])
        log.append((env.now, f"all {sorted(r.values())}"))
        t3, t4 = env.timeout(3, "c"), env.timeout(1, "d")
        r = yield env.any_of([t3, t4])
        log.append((env.now, f"any {sorted(r.values())}"))
        r = yield env.timeout(1, "e") & env.timeout(1, "f")
        log.append((env.now, f"and {sorted(r.values())}"))
        r = yield env.timeout(4, "g") | env.timeout(2, "h")
        log.append((env.now, f"or {sorted(r.values())}"))
        r = yield env.all_of([])
        log.append((env.now, f"empty {len(list(r.values()))}"))

    env.process(proc())


@runs_to_end
def failures(m, env, log):
    """Failed events raise inside the waiting process; child exceptions too."""
    ev = env.event()

    def victim():
        try:
            yield ev
        except ValueError as e:
            log.append((env.now, f"caught {e}"))
        yield env.timeout(1)
        log.append((env.now, "victim goes on"))

    def killer():
        yield env.timeout(2)
        ev.fail(ValueError("boom"))
        log.append((env.now, "failed it"))

    def bad_child():
        yield env.timeout(1)
        raise KeyError("k")

    def parent():
        try:
            yield env.process(bad_child())
        except KeyError as e:
            log.append((env.now, f"child raised {e}"))

    env.process(victim())
    env.process(killer())
    env.process(parent())


@runs_to_end
def interrupts(m, env, log):
    """An interrupt is thrown into a waiting process at once."""

    def sleeper():
        try:
            yield env.timeout(10)
            log.append((env.now, "slept"))
        except m.Interrupt as i:
            log.append((env.now, f"interrupted {i.cause}"))
        yield env.timeout(1)
        log.append((env.now, "sleeper done"))

    def waker(p):
        yield env.timeout(4)
        p.interrupt("wake")
        log.append((env.now, "waker sent"))

    p = env.process(sleeper())
    env.process(waker(p))


@runs_to_end
def spawn_ties(m, env, log):
    """A process started at time t runs before NORMAL events already due at t."""

    def child(name):
        log.append((env.now, f"{name} starts"))
        yield env.timeout(0)
        log.append((env.now, f"{name} after timeout(0)"))

    def sleeper(name, spawn):
        yield env.timeout(5)
        log.append((env.now, f"{name} woke"))
        if spawn:
            env.process(child(name + ".child"))
        e = env.event()
        e.succeed()
        yield e
        log.append((env.now, f"{name} after own event"))

    for i in range(3):
        env.process(sleeper(f"s{i}", spawn=i != 2))


def program(m, stores, n_res, progs, until=None, stepwise=False):
    """Interpreter of random process programs over stores, resources, events."""
    env = m.Environment()
    log = []
    sts = [m.Store(env, capacity=c) for c in stores]
    res = [m.Resource(env, capacity=c) for c in (1, 2)[:n_res]]
    evs = [env.event() for _ in range(3)]

    def proc(i, ops):
        log.append((env.now, f"p{i} starts"))
        for n, (op, a, b) in enumerate(ops):
            if op == "t":
                yield env.timeout(a)
            elif op == "put":
                yield sts[a % len(sts)].put((i, n))
            elif op == "get":
                item = yield sts[a % len(sts)].get()
                log.append((env.now, f"p{i} got {item}"))
            elif op == "req" and res:
                with res[a % len(res)].request() as req:
                    yield req
                    yield env.timeout(b)
            elif op == "sig":
                if not evs[a % 3].triggered:
                    evs[a % 3].succeed((i, n))
            elif op == "wait":
                v = yield evs[a % 3]
                log.append((env.now, f"p{i} saw {v}"))
            elif op == "spawn":
                v = yield env.process(proc(100 + i, [("t", a, 0), ("t", b, 0)]))
                log.append((env.now, f"p{i} child {v}"))
            log.append((env.now, f"p{i} {op} {a} {b}"))
        return i

    for i, ops in enumerate(progs):
        env.process(proc(i, ops))
    if until:
        env.run(until=until)
        log.append((env.now, f"stopped, peek {env.peek()}"))
        env.run()
    else:
        _run(env, stepwise=stepwise)
    log.append((env.now, "end"))
    return log


# ---------------------------------------------------------------- tests

@pytest.mark.parametrize("service,caps", [
    ((3, 5, 4, 7, 2), (2, 2, 2, 2, 2)),
    ((1, 1, 1), (1, 1, 1)),
    ((0, 2, 0), (1, 3, 1)),
    ((5, 1, 1, 1), (1, 1, 1, 1)),
    ((2, 2), (INF, 1)),
])
def test_tandem_pipeline(service, caps):
    log = check(tandem, service, caps, 25)
    assert log[-1][1] == "end" and sum("sink" in lab for _, lab in log) == 25


def test_tandem_several_servers_per_stage():
    check(tandem, (4, 3, 6), (2, 1, 3), 30, servers=2, gap=1)


@pytest.mark.parametrize("capacity", [1, 2, 3])
def test_shared_resource_with_ties(capacity):
    users = [(0, 3), (0, 2), (0, 2), (1, 1), (2, 0), (2, 4), (3, 1), (3, 1)]
    check(shared_resource, capacity, users)


def test_events_between_processes():
    check(signals)


def test_process_return_values():
    log = check(returns)
    assert log[-1][1] == "values parent done 7 alive False"


def test_run_until_stops_midway():
    log = check(until_model)
    assert (10, "stop1 peek=10") in log


def test_until_event_with_other_waiters():
    check(until_event_with_waiters)


def test_shared_timeout_and_dead_processes():
    check(shared_timeout)


def test_conditions():
    check(conditions)


def test_failures_inside_processes():
    check(failures)


def test_process_started_among_simultaneous_events():
    check(spawn_ties)


def test_interrupts():
    check(interrupts)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 5).flatmap(lambda n: st.tuples(
    st.lists(st.integers(0, 6), min_size=n, max_size=n),
    st.lists(st.sampled_from([1, 1, 2, 3, INF]), min_size=n, max_size=n),
    st.integers(0, 30), st.integers(1, 2), st.integers(0, 3))))
def test_random_tandem_pipelines(case):
    service, caps, n_jobs, servers, gap = case
    check(tandem, tuple(service), tuple(caps), n_jobs, servers=servers, gap=gap)


_op = st.tuples(st.sampled_from(["t", "t", "put", "get", "req", "sig", "wait", "spawn"]),
                st.integers(0, 3), st.integers(0, 2))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from([1, 2, INF]), min_size=1, max_size=3),
       st.integers(0, 2),
       st.lists(st.lists(_op, max_size=8), min_size=1, max_size=5),
       st.one_of(st.none(), st.integers(1, 8)))
def test_random_programs(stores, n_res, progs, until):
    check(program, stores, n_res, progs, until=until)
