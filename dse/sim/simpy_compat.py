"""Present ``dse.sim`` under SimPy's module names, and nothing else.

``install()`` puts module objects named ``simpy``, ``simpy.core``,
``simpy.events``, ``simpy.exceptions``, ``simpy.resources``,
``simpy.resources.resource``, ``simpy.resources.store``, ``simpy.util`` and
``simpy.rt`` into ``sys.modules`` (:data:`NAMES`); each holds the
``dse.sim`` objects that SimPy defines under the same name in that module.
No behaviour is added, wrapped or changed: every attribute is the
``dse.sim`` object itself.  A SimPy name that dse.sim does not provide
(``Container``, ``PriorityStore``, ``RealtimeEnvironment``, ...;
:data:`MISSING`) is a :class:`NotProvided` marker, so that a module naming
it imports and code using it raises NotImplementedError.

Used by tests/sim/simpy_plugin.py (a pytest plugin that calls ``install()``) to
run SimPy's own test suite against dse.sim (tests/sim/test_simpy_suite.py),
and by dse/bench/simpy_examples.py to run SimPy's examples on dse.sim.
Importing this module changes nothing; only ``install()`` does.
"""

from __future__ import annotations

import sys
import types

from dse import sim
from dse.sim import util

# SimPy module -> the names it defines that dse.sim also provides.
NAMES = {
    "simpy": ["Environment", "Event", "Timeout", "Process", "AllOf", "AnyOf",
              "Interrupt", "Resource", "Store"],
    "simpy.core": ["Environment", "EmptySchedule", "StopSimulation", "Infinity"],
    "simpy.events": ["Event", "Timeout", "Initialize", "Process", "Condition",
                     "ConditionValue", "AllOf", "AnyOf", "Interrupt", "PENDING",
                     "URGENT", "NORMAL"],
    "simpy.exceptions": ["Interrupt", "StopSimulation"],
    "simpy.resources": [],
    "simpy.resources.resource": ["Resource", "Request", "Release"],
    "simpy.resources.store": ["Store", "StorePut", "StoreGet"],
    "simpy.util": ["start_delayed", "subscribe_at"],
    "simpy.rt": [],
}

# SimPy names that dse.sim does not provide: they map to a marker that fails
# when used (so that a module naming one imports and only the tests
# using it fail), not to an implementation.
MISSING = {
    "simpy": ["Container", "PriorityResource", "PreemptiveResource",
              "PriorityStore", "FilterStore", "PriorityItem",
              "RealtimeEnvironment", "SimPyException"],
    "simpy.resources.resource": ["PriorityResource", "PreemptiveResource",
                                 "Preempted", "PriorityRequest"],
    "simpy.resources.store": ["PriorityStore", "FilterStore", "PriorityItem"],
    "simpy.rt": ["RealtimeEnvironment"],
}


class NotProvided:
    """Stands for a SimPy name that dse.sim does not provide."""

    def __init__(self, name: str) -> None:
        self._name = name
        self.__name__ = name.rpartition(".")[2]

    def _fail(self, *args, **kwargs):
        raise NotImplementedError(f"{self._name} is not provided by dse.sim")

    __call__ = _fail

    def __getattr__(self, attr):
        if attr.startswith("__"):  # introspection (pytest ids, copy, ...)
            raise AttributeError(attr)
        self._fail()

    def __repr__(self) -> str:
        return f"<{self._name}: not provided by dse.sim>"


def modules() -> dict:
    """The module objects, by name (not installed)."""
    mods = {}
    for name, attrs in NAMES.items():
        mod = types.ModuleType(name, f"dse.sim under SimPy's name {name!r}")
        for attr in attrs:
            setattr(mod, attr, getattr(util if name == "simpy.util" else sim, attr))
        for attr in MISSING.get(name, ()):
            setattr(mod, attr, NotProvided(f"{name}.{attr}"))
        mods[name] = mod
    for name, mod in mods.items():  # submodules as attributes of parents
        parent, _, child = name.rpartition(".")
        if parent:
            setattr(mods[parent], child, mod)
    return mods


def install() -> dict:
    """Put the modules into ``sys.modules``, replacing any real simpy ones;
    return those replaced (for :func:`uninstall`)."""
    old = {n: m for n, m in sys.modules.items() if n == "simpy" or n.startswith("simpy.")}
    for name in old:
        del sys.modules[name]
    sys.modules.update(modules())
    return old


def uninstall(old: dict) -> None:
    """Undo :func:`install`: put back the modules it returned."""
    for name in [n for n in sys.modules if n == "simpy" or n.startswith("simpy.")]:
        del sys.modules[name]
    sys.modules.update(old)

