"""The report's parts: cost, Pareto front, sensitivity, axes, timeline, renderers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dse.api import ray_stream, resolve_geometry
from dse.tiers.event import simulate_event
from dse.machine.timing import machine_timing
from dse.report.data.cost import machine_cost, point_cost, vcp_nodes
from dse.report.document.blocks import Document
from dse.report.figures import figure, finish
from dse.report.document.html import to_html
from dse.report.document.markdown import to_markdown
from dse.report.document.from_markdown import blocks_from_markdown
from dse.report.pareto import pareto_front
from dse.report.data.results import find_axes, results_from_rows
from dse.report.data.sensitivity import bins_of, sensitivities
from dse.report.data.timeline import trace_window, tracing_kernel

from conftest import machine


@pytest.mark.parametrize("leaves, arity, nodes", [
    (512, 2, 511), (64, 2, 63), (512, 4, 128 + 32 + 8 + 2 + 1), (100, 2, 50 + 25 + 13 + 7
    + 4 + 2 + 1), (1, 2, 0), (9, 3, 4)])
def test_vcp_tree_node_counts(leaves, arity, nodes):
    assert vcp_nodes(leaves, arity) == nodes


def test_cost_counts_every_copy_of_the_volume():
    c = machine_cost(machine(volume__n=512).model_dump(mode="json"))
    assert c == {"memory_bytes": 3 * 512 ** 3, "vmu_nodes": 512, "vcp_nodes": 511, "luts": 512}
    c = machine_cost(machine(volume__n=128, memory__copies=1, volume__voxel_bytes=2,
                             vmu__nodes=32, vcp__arity=4).model_dump(mode="json"))
    # A 4-ary tree over 32 leaves has 8 + 2 + 1 nodes; 32 nodes under n = 128 fold, so the
    # pass accumulator adds one (docs/machine-model.md, "Folded nodes").
    assert c == {"memory_bytes": 128 ** 3 * 2, "vmu_nodes": 32, "vcp_nodes": 8 + 2 + 1 + 1,
                 "luts": 32}


def test_stored_cost_columns_win_over_computed_ones():
    import json
    row = {"config_json": json.dumps(machine().model_dump(mode="json")),
           "memory_bytes": 7, "cost_vcp_nodes": 5, "cost_total": 12.5}
    c = point_cost(row)
    assert c["memory_bytes"] == 7 and c["vcp_nodes"] == 5 and c["luts"] == 512
    assert c["cost_total"] == 12.5


def test_pareto_front_keeps_the_non_dominated_points_in_time_order():
    times = [3.0, 1.0, 2.0, 2.0, 4.0, 1.0]
    costs = [1.0, 5.0, 2.0, 3.0, 0.5, 5.0]
    assert pareto_front(times, costs) == [1, 2, 0, 4]


def _grid_rows():
    """T = c * x (the memory-like axis) with y irrelevant, on a 3 x 2 grid."""
    rows = []
    for i, x in enumerate((25.0, 50.0, 100.0)):
        for j, y in enumerate((1, 4)):
            rows.append({"point_index": 2 * i + j, "status": "done", "scene": "standard",
                         "scene_index": 0, "frame_time_s": 1e-4 * x, "memory.cycle_ns": x,
                         "vcp.arity": y, "vmu.nodes": 512, "lut.latency_ns": 10 * x,
                         "config_hash": f"h{i}{j}", "seed": 0, "wall_s": 0.0,
                         "tool_version": "t", "config_json": "{}", "bottleneck": "pvm"})
    return rows


def test_axes_constants_and_derived_keys_are_told_apart():
    rows = _grid_rows()
    axes, constants, derived = find_axes(rows, ["memory.cycle_ns", "vcp.arity", "vmu.nodes",
                                                "lut.latency_ns"], {})
    assert [a.key for a in axes] == ["memory.cycle_ns", "vcp.arity"]
    assert constants == {"vmu.nodes": 512}
    assert derived == {"lut.latency_ns": "memory.cycle_ns"}
    assert axes[0].derived == ("lut.latency_ns",)


def test_independent_random_columns_stay_axes_but_monotone_ones_follow():
    rng = np.random.default_rng(5)
    a, b = rng.random(30), rng.random(30)
    rows = [{"scene": "standard", "scene_index": 0, "x.a": float(u), "x.b": float(v),
             "x.c": 2 * float(u)} for u, v in zip(a, b)]
    axes, _, derived = find_axes(rows, ["x.a", "x.b", "x.c"], {})
    assert [ax.key for ax in axes] == ["x.a", "x.b"] and derived == {"x.c": "x.a"}
    assert axes[0].continuous


def test_elasticities_and_variance_shares_from_grid_pairs():
    rows = _grid_rows()
    res = results_from_rows("t", {"value_columns": '["memory.cycle_ns", "vcp.arity"]'}, rows)
    sens = sensitivities(res.axes, res.done)
    assert [s.key for s in sens] == ["memory.cycle_ns", "vcp.arity"]
    top, other = sens
    assert top.variance_share == pytest.approx(1.0) and other.variance_share == pytest.approx(0)
    assert top.elasticity == pytest.approx(1.0) and top.method == "pairs (4)"
    assert other.elasticity == pytest.approx(0.0, abs=1e-12)


def test_elasticities_of_a_random_design_come_from_a_log_log_fit():
    rng = np.random.default_rng(2)
    rows = []
    for i in range(40):
        x, y = float(rng.uniform(10, 100)), float(rng.uniform(1, 8))
        rows.append({"point_index": i, "status": "done", "scene": "standard", "scene_index": 0,
                     "frame_time_s": 3e-3 * x ** 0.7 * y ** -0.2, "a.x": x, "a.y": y})
    res = results_from_rows("t", {"value_columns": '["a.x", "a.y"]'}, rows)
    sens = {s.key: s for s in sensitivities(res.axes, res.done)}
    assert sens["a.x"].method == "regression" and sens["a.x"].elasticity == pytest.approx(0.7)
    assert sens["a.y"].elasticity == pytest.approx(-0.2)


def test_equal_count_bins_keep_ties_together():
    assert bins_of([5, 1, 3, 3, 9, 7], 3) == [1, 0, 0, 0, 2, 2]


@pytest.fixture(scope="module")
def paper_stream():
    cfg = machine(screen__width=96, screen__height=96)
    return cfg, ray_stream(cfg, resolve_geometry(cfg, None))


def test_the_tracing_kernel_gives_the_plain_timeline(paper_stream):
    cfg, stream = paper_stream
    timing = machine_timing(machine(screen__width=96, screen__height=96, fifo__rdp_pvm=1,
                                    vcp__node_latency_ns=120))
    plain = simulate_event(timing, stream)
    traced = simulate_event(timing, stream, kernel=tracing_kernel())
    assert traced.frame_time_ps == plain.frame_time_ps and traced.units == plain.units
    assert traced.fifo_mean_occupancy == plain.fifo_mean_occupancy


def test_traced_rays_follow_the_pipeline_rules(paper_stream):
    cfg, stream = paper_stream
    timing = machine_timing(cfg)
    w = trace_window(timing, stream, 0, 20)
    assert w.exact and w.count == 20 and [u.name for u in w.units] == \
        ["rdp", "pvm", "lut", "vcp", "sp"]
    for u in w.units:
        assert np.all(u.leave_ps - u.enter_ps >= u.latency_ps)   # a ray stays its latency
        assert np.all(np.diff(u.enter_ps) >= u.interval_ps)     # one ray per interval
    for up, down in zip(w.units, w.units[1:]):
        assert np.all(down.enter_ps >= up.leave_ps)              # FIFO order, causality
    # the first ray goes through the empty pipeline in exactly its latency
    assert int(w.units[-1].leave_ps[0] - w.units[0].enter_ps[0]) == timing.latency_ps
    mid = trace_window(timing, stream, stream.dispatched // 2, 12)
    pvm = mid.units[1]
    assert set(np.diff(pvm.enter_ps).tolist()) == {100_000}     # the bottleneck's rhythm


def test_a_window_far_into_the_frame_is_run_after_a_warm_up(paper_stream, monkeypatch):
    import dse.report.data.timeline as tl
    cfg, stream = paper_stream
    timing = machine_timing(cfg)
    exact = trace_window(timing, stream, 3000, 10)
    monkeypatch.setattr(tl, "DIRECT_LIMIT", 1000)
    warm = tl.trace_window(timing, stream, 3000, 10, warmup=200)
    assert not warm.exact and warm.warmup == 200
    # in the steady state the rays' spacing is the same either way
    for a, b in zip(exact.units, warm.units):
        assert np.diff(a.enter_ps).tolist() == np.diff(b.enter_ps).tolist()


def test_markdown_and_html_render_the_same_blocks():
    doc = Document("T <1>")
    doc.h2("Part **one**")
    doc.p("a < b & `c|d` **e**")
    doc.table(("k", "v"), [("x|y", "1,024"), ("z", "2.5")])
    doc.bullets(["one", "two `2`"])
    md = to_markdown(doc)
    page = to_html(doc)
    assert "| x\\|y | 1,024 |" in md and "|---|---:|" in md
    assert "<p>a &lt; b &amp; <code>c|d</code> <strong>e</strong></p>" in page
    assert '<td class="r">1,024</td>' in page and "<li>two <code>2</code></li>" in page
    assert "<title>T &lt;1&gt;</title>" in page and '<h2 id="part-one">' in page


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


def test_study_markdown_becomes_blocks():
    text = ("Intro line\ncontinues.\n\n**Table**\n\n| a | b |\n|---|---:|\n| 1 | 2 |\n\n"
            "# Big\n\n- x\n- y\n\n![pic](p.png)\n")
    blocks = blocks_from_markdown(text, top_level=4)
    kinds = [type(b).__name__ for b in blocks]
    assert kinds == ["Para", "Para", "Table", "Heading", "Bullets", "Para"]
    assert blocks[0].text == "Intro line continues."
    assert blocks[2].rows == (("1", "2"),) and blocks[2].align == ("l", "r")
    assert blocks[3].level == 4 and "not embedded" in blocks[5].text


def test_reference_lines_are_left_out_far_from_the_data():
    from dse.report.figures import reference_lines
    with figure(3, 2) as fig:
        ax = fig.subplots()
        assert reference_lines(ax, [20.0, 30.0]) is None
        assert len(ax.lines) == 3
        note = reference_lines(ax, [0.1, 0.2])
        assert note is not None and "above" in note
    assert math.isclose(1e3 / 30, 33.333333333333336)
