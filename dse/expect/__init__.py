"""Regression checks on modelled figures: ``dse check`` (an expectations file) and ``dse diff``.

* :mod:`.spec` reads and validates an expectations file;
* :mod:`.compare` compares values with absolute or relative tolerances (pure);
* :mod:`.run` evaluates the cases with :func:`dse.api.simulate` and rewrites
  the file's expected values (``--update``);
* :mod:`.table` formats the rows as a text table.

Every pinned field becomes one :class:`dse.expect.compare.Row` (expected, actual, the
change in the field's unit and relative to the expected value, the tolerance, the
verdict); ``dse check`` exits 1 when a row moved, ``dse diff`` lists B against A.
The golden timing figures of the test suite, ``tests/golden/timing.json``, are such
a file.
"""
