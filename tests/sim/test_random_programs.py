"""Differential test: random programs run on SimPy and on dse.sim must log
the same thing.

A seeded generator writes each program as data: a few stores, resources and
shared events; processes that time out, put and get (some with a patience:
``get | timeout``, cancelled on giving up), request and release resources
(``with`` blocks and explicit releases), wait on ``all_of``/``any_of``
conditions, succeed and fail shared events, interrupt each other, spawn
children that may raise, and return values; and a driver that advances the
simulation by ``run(until=t)``, ``run(until=<a store put/get or resource
request/release event>)``, ``step()`` and ``peek()`` before a final
``run()``.  Errors that escape ``run()``/``step()`` are logged (type and
arguments) and the driver goes on.  The interpreter logs ``(now, text)``
lines; both kernels must give identical logs.
"""

from __future__ import annotations

import random
import re

import pytest

simpy = pytest.importorskip("simpy")

from dse import sim  # noqa: E402

N_SEEDS = 400
CHUNKS = 8

OPS = ["t", "t", "t0", "put", "get", "get_patient", "req", "req_explicit",
       "all", "any", "sig", "fail", "wait", "interrupt", "spawn", "spawn_bad"]


def gen_program(rng: random.Random) -> dict:
    n_proc = rng.randint(1, 6)
    return {
        "stores": [rng.choice([1, 1, 2, 3, None]) for _ in range(rng.randint(1, 3))],
        "resources": [rng.randint(1, 2) for _ in range(rng.randint(0, 2))],
        "n_events": 3,
        "procs": [[(rng.choice(OPS), rng.randint(0, 3), rng.randint(0, 3))
                   for _ in range(rng.randint(0, 9))] for _ in range(n_proc)],
        "driver": [(rng.choice(["until_t", "until_put", "until_get", "until_req",
                                "until_rel", "step", "peek"]), rng.randint(1, 4))
                   for _ in range(rng.randint(0, 5))],
    }


def _err(e: BaseException) -> str:
    return re.sub(r" object at 0x[0-9a-f]+", "", f"{type(e).__name__}{e.args!r}")


def run_program(m, prog: dict) -> list:
    core = simpy.core if m is simpy else sim
    empty, stop = core.EmptySchedule, core.StopSimulation
    env = m.Environment()
    log = []

    def note(text):
        log.append((env.now, text))

    sts = [m.Store(env) if c is None else m.Store(env, capacity=c) for c in prog["stores"]]
    res = [m.Resource(env, capacity=c) for c in prog["resources"]]
    evs = [env.event() for _ in range(prog["n_events"])]
    procs = []

    def child(name, a, b, bad):
        yield env.timeout(a)
        if bad:
            raise KeyError(name)
        yield env.timeout(b)
        return f"{name}={a + b}"

    def body(i, ops):
        note(f"p{i} starts")
        for n, (op, a, b) in enumerate(ops):
            try:
                if op == "t":
                    v = yield env.timeout(a, value=(i, n))
                    note(f"p{i} t {a} -> {v}")
                elif op == "t0":
                    yield env.timeout(0)
                    note(f"p{i} t0")
                elif op == "put":
                    st = sts[a % len(sts)]
                    yield st.put((i, n))
                    note(f"p{i} put s{a % len(sts)} level {len(st.items)}")
                elif op == "get":
                    item = yield sts[a % len(sts)].get()
                    note(f"p{i} got {item}")
                elif op == "get_patient":
                    get = sts[a % len(sts)].get()
                    r = yield get | env.timeout(b + 1)
                    if get in r:
                        note(f"p{i} got {r[get]} in time")
                    else:
                        get.cancel()
                        note(f"p{i} gave up, triggered {get.triggered}")
                elif op == "req" and res:
                    r = res[a % len(res)]
                    with r.request() as req:
                        yield req
                        note(f"p{i} holds r{a % len(res)} count {r.count} queue {len(r.queue)}")
                        yield env.timeout(b)
                    note(f"p{i} left r{a % len(res)}")
                elif op == "req_explicit" and res:
                    r = res[a % len(res)]
                    req = r.request()
                    yield req
                    note(f"p{i} granted at {req.usage_since}")
                    yield env.timeout(b)
                    yield r.release(req)
                    note(f"p{i} released, count {r.count}")
                elif op == "all":
                    c = env.all_of([env.timeout(a), env.timeout(b, value="x")])
                    v = yield c
                    note(f"p{i} all {list(v.values())}")
                elif op == "any":
                    e = evs[a % len(evs)]
                    v = yield env.any_of([e, env.timeout(b + 1, value="late")])
                    note(f"p{i} any {list(v.values())}")
                elif op == "sig":
                    e = evs[a % len(evs)]
                    if not e.triggered:
                        e.succeed((i, n))
                        note(f"p{i} sig e{a % len(evs)}")
                    evs[a % len(evs)] = env.event() if e.processed else e
                elif op == "fail":
                    e = evs[a % len(evs)]
                    if not e.triggered:
                        e.fail(ValueError(i, n))
                        note(f"p{i} failed e{a % len(evs)}")
                elif op == "wait":
                    v = yield evs[a % len(evs)]
                    note(f"p{i} saw {v}")
                elif op == "interrupt":
                    victim = procs[a % len(procs)] if procs else None
                    if victim is not None and victim.is_alive and victim is not env.active_process:
                        victim.interrupt((i, n))
                        note(f"p{i} interrupts")
                    yield env.timeout(b)
                elif op in ("spawn", "spawn_bad"):
                    v = yield env.process(child(f"c{i}.{n}", a, b, op == "spawn_bad"))
                    note(f"p{i} child {v}")
            except m.Interrupt as e:
                note(f"p{i} interrupted {e.cause} at op {n}")
            except (ValueError, KeyError) as e:
                note(f"p{i} caught {_err(e)}")
        return i

    for i, ops in enumerate(prog["procs"]):
        procs.append(env.process(body(i, ops)))

    def guarded(what, fn):
        try:
            v = fn()
            note(f"{what} -> {v!r}")
        except empty:
            note(f"{what} -> empty")
        except stop as e:  # step() processing a stale until event's stop
            note(f"{what} stopped {e.args!r}")
        except (ValueError, KeyError, RuntimeError) as e:
            note(f"{what} raised {_err(e)}")

    for cmd, k in prog["driver"]:
        if cmd == "until_t":
            guarded(f"run(until=now+{k})", lambda: env.run(until=env.now + k))
        elif cmd in ("until_put", "until_get") and sts:
            st = sts[k % len(sts)]
            ev = st.put(("drv", k)) if cmd == "until_put" else st.get()
            guarded(cmd, lambda: env.run(until=ev))
        elif cmd in ("until_req", "until_rel") and res:
            r = res[k % len(res)]
            req = r.request()
            if cmd == "until_req":
                guarded(cmd, lambda: env.run(until=req))
            else:
                guarded("until_rel", lambda: env.run(until=r.release(req)))
        elif cmd == "step":
            for _ in range(k):
                guarded("step", env.step)
        elif cmd == "peek":
            note(f"peek {env.peek()}")
    for _ in range(50):  # unhandled failures escape run(); go on after them
        try:
            env.run()
            break
        except (ValueError, KeyError, RuntimeError) as e:
            note(f"run raised {_err(e)}")
    note(f"end; alive {[p.is_alive for p in procs]}; values "
         f"{[p.value if p.triggered and p.ok else None for p in procs]}")
    return log


@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_random_programs_same_log_on_both_kernels(chunk):
    lines = 0
    for seed in range(chunk, N_SEEDS, CHUNKS):
        prog = gen_program(random.Random(seed))
        ref = run_program(simpy, prog)
        got = run_program(sim, prog)
        assert got == ref, f"seed {seed}: {prog}"
        lines += len(ref)
    assert lines > 10 * (N_SEEDS // CHUNKS)  # the programs do something
