"""A small, fast, SimPy-compatible discrete-event kernel with integer time.

It knows nothing about volume rendering.  A model that uses only this API
subset runs unchanged on ``simpy`` and on ``dse.sim`` and yields the same
timeline (see docs/event-kernel.md)::

    from dse import sim
    env = sim.Environment()
    store = sim.Store(env, capacity=2)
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
