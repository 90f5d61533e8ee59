"""A small, fast, SimPy-compatible discrete-event kernel with integer time.

It knows nothing about volume rendering.  A model that uses only this API
subset runs unchanged on ``simpy`` and on ``dse.sim`` and records the same
timeline (docs/event-kernel.md)::

    from dse import sim
    env = sim.Environment()
    store = sim.Store(env, capacity=2)

Modules, laid out as SimPy's:

* :mod:`dse.sim.events` -- Event, Timeout, Initialize, Process, Condition,
  AllOf, AnyOf, ConditionValue, and the priorities URGENT and NORMAL;
* :mod:`dse.sim.core` -- Environment (the clock and the schedule), Infinity;
* :mod:`dse.sim.loop` -- the event loop that processes the schedule, and the
  invariants it relies on;
* :mod:`dse.sim.resources` -- Store and Resource and their request kinds;
* :mod:`dse.sim.exceptions` -- Interrupt, EmptySchedule, StopSimulation;
* :mod:`dse.sim.util` -- SimPy's ``start_delayed`` and ``subscribe_at``;
* :mod:`dse.sim.simpy_compat` -- dse.sim under SimPy's module names, to run
  SimPy's own tests and examples on it.
"""

from .core import Environment, Infinity
from .events import (NORMAL, PENDING, URGENT, AllOf, AnyOf, Condition,
                     ConditionValue, Event, Initialize, Process, Timeout)
from .exceptions import EmptySchedule, Interrupt, StopSimulation
from .resources import (Release, Request, Resource, Store, StoreGet,
                        StorePut)

__all__ = [
    "Environment", "Event", "Timeout", "Initialize", "Process", "Condition",
    "ConditionValue", "AllOf", "AnyOf", "Interrupt", "EmptySchedule",
    "StopSimulation", "Store", "StorePut", "StoreGet", "Resource", "Request",
    "Release", "PENDING", "URGENT", "NORMAL", "Infinity",
]
