"""Fixtures of the event-kernel tests (dse.sim)."""

from __future__ import annotations

import pytest

from dse import sim


@pytest.fixture(params=["simpy", "dse.sim"])
def m(request):
    """The kernel module a model runs on: SimPy (the reference) and dse.sim.
    A test that takes it runs once on each (skipped on SimPy if it is not
    installed), so the expected values are SimPy's."""
    if request.param == "simpy":
        return pytest.importorskip("simpy")
    return sim
