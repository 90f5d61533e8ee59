"""Timing tiers behind one interface (``dse.api.run_tier``), cross-checked against the
event model (``dse.machine``): ``analytic`` (closed form), ``vector`` (exact recurrences),
``sampled`` (the event model on a sample, with a confidence interval) and the ``auto``
choice among them (``choose``).  docs/tiers.md describes each.
"""
