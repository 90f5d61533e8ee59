"""The rewrite of SimPy's examples to integer time (dse/bench/simpy_examples.py):
delays and run limits scaled, module constants overridden, the same printed
output on both kernels."""

from __future__ import annotations

import pytest

pytest.importorskip("simpy")

from dse.bench import simpy_examples as se  # noqa: E402


def test_integer_version_scales_delays_and_run_limits():
    src = ("import simpy\nN = 3\nenv = simpy.Environment()\n"
           "def p():\n    yield env.timeout(0.25)\n    print(env.now)\n"
           "env.process(p())\nenv.run(until=N + 0.5)\nprint(env.now, N)\n")
    code = se.integer_version(src, 1000, {"N": 7})
    assert se.run_example(code, "dse.sim", 1000) == "250\n7500 7\n"
    assert se.run_example(code, "simpy", 1000) == "250\n7500 7\n"
