"""The figures' style: the same data give the same bytes, and the reference lines step
aside when the data lie far from them."""

from __future__ import annotations

import math

from dse.report.figures import figure, finish, reference_lines


def test_figures_have_no_date_and_the_same_bytes_each_time():
    def draw(fmt):
        with figure(3, 2) as fig:
            ax = fig.subplots()
            ax.plot([1, 2, 3], [3, 1, 2], label="x")
            ax.legend()
            return finish(fig, "f", "caption", fmt)
    for fmt in ("png", "svg"):
        a, b = draw(fmt), draw(fmt)
        assert a.data == b.data and a.name == f"f.{fmt}"
    svg = draw("svg").data.decode()
    assert "<dc:date>" not in svg and "Matplotlib v" not in svg


def test_reference_lines_are_left_out_far_from_the_data():
    with figure(3, 2) as fig:
        ax = fig.subplots()
        assert reference_lines(ax, [20.0, 30.0]) is None
        assert len(ax.lines) == 3
        note = reference_lines(ax, [0.1, 0.2])
        assert note is not None and "above" in note
    assert math.isclose(1e3 / 30, 33.333333333333336)


def test_importing_the_figures_does_not_load_matplotlib():
    import subprocess
    import sys
    code = ("import sys, dse.report.figures, dse.report.exploration.build, "
            "dse.report.reproduce.run; print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
