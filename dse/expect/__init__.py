"""Regression checks on modelled figures: ``dse check`` (an expectations file) and ``dse diff``.

* :mod:`.spec` reads and validates an expectations file;
* :mod:`.compare` compares values with absolute or relative tolerances (pure);
* :mod:`.run` evaluates the cases with :func:`dse.api.simulate` and rewrites
  the file's expected values (``--update``);
* :mod:`.table` formats the rows as a text table.
"""
