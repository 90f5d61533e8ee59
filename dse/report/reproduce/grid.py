"""The reproduction report's section on the grid over n and the memory cycle.

It reads ``r["sweep"]`` (the n x cycle table: vector tier and closed form per
cell), ``r["event_checks"]`` (the event model at the table's corners),
``r["fine_grid"]`` (every 5 ns per n, exact tier) and ``r["_grid_rows"]``, the
fine grid as sweep-store rows, so that the sweep report's maps
(:data:`MAP_CYCLES_NS`), sensitivity and cost figures draw it as they would a
sweep.  Costs are the model's counts stored in those rows."""

from __future__ import annotations

from ..data.cost import COST_MEASURES, point_cost, speed_cost_front
from ..data.results import SweepResults, results_from_rows
from ..data.sensitivity import sensitivities
from ..document import Document
from ..figures import bottleneck_figure, cost_figure, heatmap_figure
from ..text import fmt_num, fmt_time
from .figures import cycle_lines_figure

__all__ = ["grid_section"]


#: Memory cycles of the maps (every 15 ns, like sweeps/n-by-cycle.yaml).
MAP_CYCLES_NS = tuple(range(25, 191, 15))


def _limits_sentence(r: dict) -> str:
    """Which units other than the memory limit cells of the n x cycle table, and at which cycles."""
    others = {}
    for p in r["sweep"]:
        e = p["vector"]
        if e["bottleneck"] != "pvm":
            u = e["units"][e["bottleneck"]]
            others.setdefault((e["bottleneck"], u["interval_s"]), []).append(p["cycle_ns"])
    if not others:
        return "The memory (PVM) limits every case."
    parts = [f"at {', '.join(str(c) for c in sorted(set(cycles)))} ns the {unit.upper()} "
             f"({fmt_time(ii)} per ray) limits the machine"
             for (unit, ii), cycles in sorted(others.items())]
    return ("Where the memory is faster than another unit, that unit sets the pace: "
            + "; ".join(parts) + ". A faster memory alone does not make a faster machine.")


def _pace_sentence(fine: list) -> str:
    """Where a unit other than the memory limits the fine grid, and which."""
    others = sorted({(p["cycle_ns"], p["bottleneck"]) for p in fine if p["bottleneck"] != "pvm"})
    if not others:
        return "The memory (PVM) limits at every memory cycle."
    cycles = [c for c, _ in others]
    units = sorted({u.upper() for _, u in others})
    return (f"From {fmt_num(min(cycles))} to {fmt_num(max(cycles))} ns the "
            f"{' and '.join(units)}, not the memory, sets the pace.")


def _grid_results(r: dict) -> SweepResults:
    """The fine grid's rows as a :class:`~dse.report.data.results.SweepResults` over n and the
    memory cycle."""
    meta = {"name": "reproduce: n x memory cycle", "value_columns":
            '["volume.n", "memory.cycle_ns"]', "fidelity": "analytic"}
    return results_from_rows("dse reproduce", meta, r["_grid_rows"])


def grid_section(doc: Document, r: dict, fmt: str) -> None:
    """Frame time over the memory cycle and n (standard view, culling on): the table with
    each cell's bottleneck and the event model's agreement at the corners, the lines
    of the fine grid, its frame-time and bottleneck maps (every 15 ns), the
    elasticities, and cost against speed."""
    doc.h2("Frame time over memory cycle and n (standard view, culling on)")
    by = {(p["n"], p["cycle_ns"]): p["vector"] for p in r["sweep"]}
    sizes_n = sorted({n for n, _ in by})        # the table's axes, as computed
    cycles_ns = sorted({c for _, c in by})
    doc.table(["n"] + [f"{c} ns" for c in cycles_ns],
              [[str(n)] + [f"{by[(n, c)]['frame_time_s'] * 1e3:.3f} ms "
                           f"({by[(n, c)]['bottleneck']})" for c in cycles_ns]
               for n in sizes_n])
    worst = max(p["rel_diff"] for p in r["sweep"])
    checks = r.get("event_checks") or []
    agree = all(c["equal"] for c in checks)
    doc.p("Each cell: the frame time and, in brackets, the unit that limits it (the vector "
          "tier, exact for every configuration"
          + (f"; the event model gives the same frame time to the picosecond at the "
             f"{len(checks)} corners of the table" if checks and agree else
             "; the event model DIFFERS at a corner of the table, see results.json"
             if checks else "") + "). "
          "The standard view scales with n, so the number of dispatched rays is nearly the same "
          "for every n; n changes the VCP tree's depth (latency) and the memory size, not the "
          "rate. " + _limits_sentence(r) + " "
          f"Largest relative difference between the closed form and the exact tiers over the "
          f"sweep: {worst:.1e}.")
    fine = r.get("fine_grid") or []
    if not fine:
        return
    tiers = sorted({p["tier"] for p in fine})
    cycles = sorted({p["cycle_ns"] for p in fine})
    steps = {b - a for a, b in zip(cycles, cycles[1:])}
    every = (f"every {steps.pop():g} ns" if len(steps) == 1 else
             f"at {len(cycles)} memory cycles")
    doc.figure(cycle_lines_figure(fine, sizes_n, "sweep-lines",
                                  f"Frame time against memory cycle for each n, {every} "
                                  f"({', '.join(tiers)} tier: exact here). "
                                  + _pace_sentence(fine), fmt))
    res = _grid_results(r)
    sub = [row for row in r["_grid_rows"] if row["memory.cycle_ns"] in MAP_CYCLES_NS]
    mres = results_from_rows("dse reproduce", res.meta, sub)
    axes = {a.key: a for a in mres.axes}
    if "memory.cycle_ns" in axes and "volume.n" in axes:
        doc.figure(heatmap_figure(mres, [(axes["memory.cycle_ns"], axes["volume.n"])],
                                  "frame_time_s", "sweep-map",
                                  "Frame time (ms) over memory cycle and n.", fmt))
        doc.figure(bottleneck_figure(mres, axes["memory.cycle_ns"], axes["volume.n"],
                                     "sweep-bottleneck", "The unit that limits the machine "
                                     "at each memory cycle and n.", fmt))
    sens = {s.key: s for s in sensitivities(res.axes, res.done)}
    cyc, n = sens.get("memory.cycle_ns"), sens.get("volume.n")
    if cyc is not None and cyc.elasticity is not None and n is not None and \
            n.elasticity is not None:
        doc.p(f"Sensitivity over the fine grid: the elasticity d ln T / d ln(memory cycle) is "
              f"{cyc.elasticity_low:+.3f} where the VCP limits and up to "
              f"{cyc.elasticity_high:+.3f} where the memory does (median {cyc.elasticity:+.3f}); "
              f"that of n is at most {n.elasticity_high:+.4f}. The memory cycle explains "
              f"{cyc.variance_share:.1%} of the variance of ln T, n "
              f"{n.variance_share:.1%}.")
    _cost_section(doc, res, fmt)


def _cost_section(doc: Document, res: SweepResults, fmt: str) -> None:
    """Cost against speed over the fine grid's machines: the Pareto front in memory
    against frame time (listed), and the memory and VCP node counts against frame
    time (figure)."""
    done = res.done
    costs = [point_cost(row) for row in done]
    labels = dict(COST_MEASURES)
    series = {k: [c[k] for c in costs] for k, _ in COST_MEASURES}
    doc.h3("Cost against speed")
    times = [row["frame_time_s"] * 1e3 for row in done]
    front = speed_cost_front(times, [float(c["memory_bytes"]) for c in costs])
    names = "; ".join(f"n = {done[i]['volume.n']} at {fmt_num(done[i]['memory.cycle_ns'])} ns "
                      f"({times[i]:.3f} ms, {costs[i]['memory_bytes'] / 2 ** 20:,.6g} MiB)"
                      for i in front)
    doc.p("Hardware cost of the grid's machines: the volume memory with its 3 copies "
          "(3 x n³ bytes), n VMU nodes, n - 1 VCP nodes and n c/α LUTs (the VMU nodes and "
          "the LUTs grow like the VCP nodes and are not drawn). The screen, not n, sets the "
          "ray count, so a smaller volume is cheaper in every measure and about as fast. "
          f"The Pareto front in memory against frame time has {len(front)} point"
          f"{'' if len(front) == 1 else 's'}: {names}.")
    series = {k: series[k] for k in ("memory_bytes", "vcp_nodes")}
    doc.figure(cost_figure(times, series, labels,
                           [row.get("bottleneck") for row in done], "sweep-cost",
                           "Cost measures against frame time over the fine grid; the step "
                           "line joins the Pareto front. Vertical lines: 25 ms, 30 and 60 "
                           "frames/s.", fmt))
