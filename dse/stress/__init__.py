"""Stress runner: a fixed matrix of extreme inputs, and the report in reports/stress/.

:mod:`.matrix` holds the categories and their cases (renderer, fixed point, timing,
bad input, too large), with :mod:`.fixedpoint` (the fixed-point error and its bound)
and :mod:`.volumes` (hostile volume files); :mod:`.load` runs the 100,000-point
sweep in a subprocess and measures its memory; :mod:`.run` runs them all and writes
the report.  ``dse stress`` and ``python -m dse.stress`` are the same command;
``docs/stress.md`` says how the cases and the bound are chosen.
"""
