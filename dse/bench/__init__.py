"""Benchmarks (run as scripts: ``python -m dse.bench.<name>``)."""
