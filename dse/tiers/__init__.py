"""Cheaper timing tiers, cross-checked against the event model (``dse.machine``)."""
