"""pytest plugin (``-p simpy_plugin``): make ``import simpy`` give dse.sim.

Loaded before any conftest or test module, so SimPy's own test suite runs
against dse.sim through the name-only adapter dse/sim/simpy_compat.py.
"""

from dse.sim.simpy_compat import install

install()
