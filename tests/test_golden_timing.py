"""Golden modelled latencies and frame times, through ``dse check`` (tests/golden/timing.json).

The file is an expectations file (docs/check.md): its cases name the model, the
overrides and the scene; its tolerances are relative 1e-9 on times, exact on the
rest.  Rewritten only with ``pytest --update-golden`` (or ``dse check FILE
--update``); the closed form is checked against the same values.
"""

from __future__ import annotations

from dse.expect.run import run_check
from dse.expect.table import rows_table

from conftest import GOLDEN

FILE = GOLDEN / "timing.json"


def test_event_model_matches_golden_values(update_golden):
    report = run_check(FILE, update=update_golden)
    assert report.rows and (update_golden or report.ok), rows_table(report.moved)


def test_closed_form_matches_the_same_golden_values():
    report = run_check(FILE, fidelity="analytic")
    assert report.ok, rows_table(report.moved)
