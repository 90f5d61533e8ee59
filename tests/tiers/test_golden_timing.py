"""Golden modelled latencies and frame times, through ``dse check`` (tests/golden/timing.json).

The file is an expectations file (docs/check.md): its cases name the model, the
overrides and the scene; its tolerances are relative 1e-9 on times, exact on the
rest.  Rewritten only with ``pytest --update-golden`` (or ``dse check FILE
--update``); the closed form is checked against the same values.
"""

from __future__ import annotations

from dse.expect.run import run_check
from dse.expect.table import rows_table

import pytest


@pytest.fixture
def expectations(golden_dir):
    """The expectations file of the golden latencies and frame times."""
    return golden_dir / "timing.json"


def test_event_model_matches_golden_values(expectations, update_golden):
    report = run_check(expectations, update=update_golden)
    assert report.rows and (update_golden or report.ok), rows_table(report.moved)


def test_vector_tier_matches_the_same_golden_values(expectations):
    report = run_check(expectations, fidelity="vector")
    assert report.ok, rows_table(report.moved)


def test_closed_form_matches_where_exact_and_bounds_the_frame_elsewhere(expectations):
    # The RDP's span set-ups (rdp.cull_mode: spans, the default) make the closed form a
    # lower bound on culled views: there only the frame time may move, and only down.
    report = run_check(expectations, fidelity="analytic")
    assert any(r.ok for r in report.rows)
    for r in report.moved:
        assert r.field == "frame_time_s" and r.actual < r.expected, r
        assert r.case != "paper-full-screen"          # no culling: exact
    assert {r.case for r in report.moved} >= {"paper-standard-view"}
