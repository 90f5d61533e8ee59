"""Stress runner: a fixed matrix of extreme inputs, and the report in reports/stress/."""
