"""The reproduction report of the paper (``dse reproduce``) as a Document.

Built from the dict of :func:`dse.reproduce.compute_reproduction` only (no
computation here); Markdown and HTML are rendered from the same blocks.
"""

from __future__ import annotations

from typing import Optional

from .paper import PAPER_FRAME_S, PAPER_PIXELS
from .against_rtl import against_rtl, load_rtl_results
from ..figures import bench_figure, cost_figure
from ..data.cost import COST_MEASURES, point_cost, speed_cost_front
from ..document.blocks import Document
from ..figures import gantt_figure
from ..figures import bottleneck_figure, heatmap_figure
from ..document.from_markdown import blocks_from_markdown
from .assumptions import assumptions_section
from .figures import bars_figure, cycle_lines_figure, headline_figure
from ..data.results import SweepResults, results_from_rows
from ..data.sensitivity import sensitivities
from .study import frames_figure, study_figures
from ..text import fmt_num, fmt_time

__all__ = ["reproduction_document", "SECTIONS", "headline", "headline_text"]

#: Memory cycles of the maps (every 15 ns, like sweeps/n-by-cycle.yaml).
MAP_CYCLES_NS = tuple(range(25, 191, 15))


def _ms(s: float) -> str:
    return f"{s * 1e3:.6f} ms"


def _limits_sentence(r: dict) -> str:
    """Which other units limit the machine once the memory is fast enough (from the data)."""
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
    """Where a unit other than the memory limits the fine grid (from the data)."""
    others = sorted({(p["cycle_ns"], p["bottleneck"]) for p in fine if p["bottleneck"] != "pvm"})
    if not others:
        return "The memory (PVM) limits at every memory cycle."
    cycles = [c for c, _ in others]
    units = sorted({u.upper() for _, u in others})
    return (f"From {fmt_num(min(cycles))} to {fmt_num(max(cycles))} ns the "
            f"{' and '.join(units)}, not the memory, sets the pace.")


def _grid_results(r: dict) -> SweepResults:
    meta = {"name": "reproduce: n x memory cycle", "value_columns":
            '["volume.n", "memory.cycle_ns"]', "fidelity": "analytic"}
    return results_from_rows("dse reproduce", meta, r["_grid_rows"])


def _headline(doc: Document, r: dict, fmt: str) -> None:
    m = r["machine"]
    fe, fa = r["full_screen"]["event"], r["full_screen"]["analytic"]
    ce = r["culled_standard_view"]["event"]
    cycle_s = m["memory"]["cycle_ns"] * 1e-9
    pixels = m["screen"]["width"] * m["screen"]["height"]
    doc.h2("The headline")
    doc.p(f"The paper: {m['screen']['width']} x {m['screen']['height']} = 1/4 Mpixel, one pixel "
          f"per {m['memory']['cycle_ns']:g} ns memory cycle, so 25 ms per frame.")
    doc.table(("quantity", "value"), [
        ("pixels on the screen", f"{pixels:,}"),
        ("rays dispatched (culling off)", f"{fe['rays_dispatched']:,}"),
        ("pixels x memory cycle", f"{pixels:,} x {m['memory']['cycle_ns']:g} ns = "
                                  f"{_ms(pixels * cycle_s)}"),
        ("one ray's latency through the empty pipeline", fmt_time(fe["latency_s"])),
        ("modelled frame, event model", _ms(fe["frame_time_s"])),
        ("modelled frame, closed form", f"{_ms(fa['frame_time_s'])} (relative difference "
                                        f"{r['full_screen']['rel_diff']:.1e})"),
        ("initiation interval", fmt_time(fe["initiation_interval_s"])),
        ("bottleneck", fe["bottleneck"]),
        ("paper's figure", _ms(PAPER_FRAME_S)),
    ], align=("l", "l"))
    doc.p(f"**Why 26.2144 ms and not 25 ms.** 512 x 512 = {pixels:,} pixels, and "
          f"{pixels:,} x 100 ns = {_ms(pixels * cycle_s)}. The paper writes the pixel count as "
          f"1/4 Mpixel and multiplies as if 1/4 M were {PAPER_PIXELS:,} (decimal mega): "
          f"{PAPER_PIXELS:,} x 100 ns = 25 ms, {(pixels / PAPER_PIXELS - 1) * 100:.2f} % short. "
          "The machine itself needs one memory cycle per ray in the PVM, its slowest unit, so "
          "the model's frame is (rays - 1) x 100 ns plus one ray's latency through the pipeline "
          f"(RDP set-up, memory, LUT, the VCP tree's {r['vcp_levels']} levels, "
          f"SP): {_ms(fe['frame_time_s'])}.")
    doc.figure(headline_figure(
        [("paper: 1/4 M x 100 ns, 1/4 M read as 250,000", PAPER_FRAME_S * 1e3, "#b00020"),
         (f"{pixels:,} pixels x 100 ns", pixels * cycle_s * 1e3, "#999999"),
         ("model, full screen (event)", fe["frame_time_s"] * 1e3, "#0072B2"),
         ("model, standard view, culling on (event)", ce["frame_time_s"] * 1e3, "#56B4E9")],
        "headline", "The paper's 25 ms beside the exact product and the event model's frames. "
                    "Vertical lines: 25 ms, 30 and 60 frames/s.", fmt))
    windows = r.get("_windows")
    if windows:
        doc.h3("The pipeline, ray by ray")
        doc.p("The event model of the paper's machine on the standard view, traced per ray "
              "(the Gantt chart below). The PVM serves one ray per 100 ns memory cycle without "
              "a pause: it is the bottleneck. The units after it are faster and wait for it; "
              "the RDP before it is faster too and, once the 4-ray FIFO is full, waits for "
              "room (hatched). One ray's latency through the empty pipeline is "
              f"{fmt_time(fe['latency_s'])}, paid once per frame; after that one pixel leaves "
              "per memory cycle.")
        doc.figure(gantt_figure(windows, "timeline", "Pipeline Gantt chart of the paper's "
                                "machine (standard view, culling on): the first rays and the "
                                "steady state.", fmt))


def _culling(doc: Document, r: dict, fmt: str) -> None:
    fe = r["full_screen"]["event"]
    ce = r["culled_standard_view"]["event"]
    doc.h2("Ray culling on the standard view")
    doc.p("The standard view (docs/conventions.md) sees the whole 512^3 volume obliquely. The "
          "RDP sends only the rays that meet the volume's box:")
    doc.table(("", "rays dispatched", "frame time", "frames/s", "bottleneck"), [
        ("culling off", f"{fe['rays_dispatched']:,}", _ms(fe["frame_time_s"]),
         f"{fe['frames_per_s']:.2f}", fe["bottleneck"]),
        ("culling on", f"{ce['rays_dispatched']:,}", _ms(ce["frame_time_s"]),
         f"{ce['frames_per_s']:.2f}", ce["bottleneck"])])
    doc.p(f"Culling removes {ce['rays_culled']:,} of {ce['rays_total']:,} rays "
          f"({ce['rays_culled'] / ce['rays_total']:.1%}), and the frame shrinks in proportion: "
          f"{fe['frame_time_s'] / ce['frame_time_s']:.3f}x faster.")
    scenes = r.get("scenes") or []
    if scenes:
        doc.h3("On the committed scenes")
        doc.p("The same machine (512^3, 512 x 512 screen) on each scene of `models/scenes/` "
              "whose size needs no volume file (the closed form, exact here, or the vector "
              "tier). With culling off every scene costs the full screen; with culling on the "
              "frame follows the rays that meet the volume.")
        rows = []
        for s in scenes:
            rows.append((s["scene"], f"`{s['file']}`", " x ".join(str(d) for d in s["dims"]),
                         f"{s['rays_dispatched']:,}", f"{s['culled_fraction']:.1%}",
                         _ms(s["frame_off_s"]), _ms(s["frame_on_s"]),
                         f"{s['frame_off_s'] / s['frame_on_s']:.2f}x", s["bottleneck_on"]))
        doc.table(("scene", "file", "volume", "rays dispatched", "culled", "culling off",
                   "culling on", "speed-up", "bottleneck"), rows)
        skipped = r.get("scenes_skipped") or []
        if skipped:
            doc.p("Left out: " + "; ".join(f"`{s['file']}` ({s['why']})" for s in skipped)
                  + ".")
        doc.figure(bars_figure([s["scene"] for s in scenes],
                               [("culling off", [s["frame_off_s"] * 1e3 for s in scenes],
                                 "#bbbbbb"),
                                ("culling on", [s["frame_on_s"] * 1e3 for s in scenes],
                                 "#0072B2")],
                               "culling", "Frame time with and without ray culling on each "
                               "scene (ms). Vertical lines: 25 ms, 30 and 60 frames/s.", fmt))


def _interpolation(doc: Document, r: dict, fmt: str) -> None:
    rows = r.get("interpolation") or []
    if not rows:
        return
    doc.h2("Discrete against continuous: cost and image error")
    doc.p("The continuous model reads the 4 voxels around each sample on its plane "
          "(bilinear, instead of trilinear's 8). On single-ported banks that is 4 memory "
          "cycles per plane, so the PVM needs 4 cycles per ray; banks split by coordinate "
          "parity read the 4 at once (`vmu.split_banks`). The paper's printed weights "
          "(`bilinear_literal`, with its extra -2xy) cost the same as the continuous model. "
          "Standard view, culling on:")
    base = rows[0]["frame_time_s"]
    doc.table(("model", "PVM cycles per ray", "frame time", "frames/s", "against discrete",
               "bottleneck", "tier"),
              [(x["variant"], str(x["pvm_cycles_per_ray"]), _ms(x["frame_time_s"]),
                f"{1 / x['frame_time_s']:.2f}", f"{x['frame_time_s'] / base:.3f}x",
                x["bottleneck"], x["tier"]) for x in rows])
    doc.figure(bars_figure([x["variant"] for x in rows],
                           [("frame time", [x["frame_time_s"] * 1e3 for x in rows],
                             "#0072B2")],
                           "interpolation", "Frame time of each interpolation model (ms), "
                           "standard view with culling.", fmt))
    st = r.get("_study") or {}
    doc.h3("Image error")
    fr = r.get("_frames") or {}
    if fr.get("status") == "done":
        psnr = fr["psnr_db"]
        shown = ", ".join(f"{k} {v:.2f} dB" if v is not None else f"{k} identical"
                          for k, v in psnr.items())
        doc.p(f"The machine's frames of `{fr['scene']}` (n = {fr['n']}, "
              f"{fr['pixels']} x {fr['pixels']} screen) beside the float64 reference ray "
              f"caster, and where they differ. PSNR against the reference: {shown}.")
        doc.figure(frames_figure(fr["_reference"], fr["_frames"],
                                 f"The reference and the machine's discrete and continuous "
                                 f"frames of {fr['scene']} (sRGB-encoded for display), and "
                                 "maps of the error.", fmt))
    elif fr.get("why"):
        doc.p(f"No frames: {fr['why']}.")
    if st.get("status") == "done":
        doc.p("From the renderer's image study (`dse.render.study`): the machine's images "
              "against a reference ray caster over view angles, Δd tables and word lengths.")
        figs = [_study_figure(f, k) for k, f in enumerate(st.get("figures") or [])]
        figs = [f for f in figs if f is not None] or study_figures(st.get("data") or {}, fmt)
        for f in figs:
            doc.figure(f)
        doc.add(*blocks_from_markdown(st.get("markdown") or "", top_level=4))
    else:
        why = st.get("why") or r.get("image_study", {}).get("why", "not run")
        doc.p(f"The image study is not reported: {why}. The timing above does not depend "
              "on it.")


def _study_figure(f, k: int):
    """A figure the study returned: a dict (name, data/png, caption) or a tuple."""
    from ..document.blocks import Figure
    if isinstance(f, Figure):
        return f
    if isinstance(f, dict):
        name = str(f.get("name") or f"study-{k}")
        data = f.get("data") or f.get("png") or f.get("svg")
        caption = str(f.get("caption", ""))
    else:
        name, data, caption = (list(f) + ["", "", ""])[:3]
    if not isinstance(data, (bytes, bytearray)):
        return None
    name = name if name.endswith((".png", ".svg")) else f"{name}.png"
    return Figure(name=f"study-{name}", data=bytes(data), caption=caption)


def _sweep(doc: Document, r: dict, fmt: str) -> None:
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
    _cost(doc, res, fmt)


def _cost(doc: Document, res: SweepResults, fmt: str) -> None:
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


def _bench(doc: Document, bench: list, files: list, fmt: str) -> None:
    doc.h2("Benchmark: run time against error")
    if not bench:
        doc.p("No benchmark results were found (`dse bench` writes them to `reports/bench/`); "
              "`docs/tiers.md` gives each tier's error.")
        return
    doc.p("From " + ", ".join(f"`{f}`" for f in files) + ": each fidelity tier's run time "
          "against its error relative to the event model.")
    rows = []
    for t in sorted({b["tier"] for b in bench}):
        pts = [b for b in bench if b["tier"] == t]
        run = sorted(b["run_s"] for b in pts)
        rows.append((t, str(len(pts)), f"{run[len(run) // 2]:.3g}",
                     _error_text(max(abs(b["error"]) for b in pts))))
    doc.table(("tier", "points", "median run time (s)", "largest relative error"), rows)
    doc.figure(bench_figure(bench, "bench", "Run time against relative error per tier "
                            "(log-log).", fmt))


def _error_text(err: float) -> str:
    return "0 (exact)" if err == 0 else f"{err:.2e}"


def _claims(doc: Document, r: dict) -> None:
    m = r["machine"]
    fe = r["full_screen"]["event"]
    ce = r["culled_standard_view"]["event"]
    cycle_s = m["memory"]["cycle_ns"] * 1e-9
    # The model's counts, as the full-screen result carries them.
    cost = {"memory_bytes": fe["memory_bytes"], **fe["cost"]}
    n = m["volume"]["n"]
    interp = {x["interpolation"] + (" split" if x["split_banks"] else ""): x
              for x in r.get("interpolation") or []}
    proto = next((p for p in r["sweep"] if p["n"] == 128 and p["cycle_ns"] == 100), None)
    vcp = fe["units"]["vcp"]
    doc.h2("What the paper claims and what the model measures")
    rows = [
        ("full 512 x 512 frame", "25 ms", _ms(fe["frame_time_s"])),
        ("pixels per memory cycle (steady state)", "1",
         f"{cycle_s / fe['initiation_interval_s']:.3f} (one ray every "
         f"{fmt_time(fe['initiation_interval_s'])})"),
        ("culling makes the frame shorter", "yes",
         f"{_ms(ce['frame_time_s'])} on the standard view"),
        ("every voxel stored 3 times (X, Y, Z banks)", f"3n³ bytes = {3 * n ** 3:,} at n = {n}",
         f"{cost['memory_bytes']:,} bytes ({cost['memory_bytes'] / 2 ** 20:,.0f} MiB)"),
        ("n VMU nodes read a ray's n voxels in one memory cycle", f"{n} nodes, 1 cycle",
         f"{cost['vmu_nodes']} nodes; PVM busy {fmt_time(fe['units']['pvm']['interval_s'])} "
         "per ray"),
        ("VCP: a binary tree of log2 n levels, one pixel per cycle",
         f"{r['vcp_levels']} levels", f"{r['vcp_levels']} levels, {cost['vcp_nodes']} nodes; "
         f"a new ray every {fmt_time(vcp['interval_s'])}, latency "
         f"{fmt_time(vcp['latency_s'])}"),
    ]
    if "continuous" in interp and "discrete" in interp:
        c, d = interp["continuous"], interp["discrete"]
        split = interp.get("continuous split")
        rows.append(("continuous model: 4 reads per sample (bilinear) instead of 8",
                     "4 reads", f"{c['pvm_cycles_per_ray']} cycles per ray on single-ported "
                                f"banks: {_ms(c['frame_time_s'])} "
                                f"({c['frame_time_s'] / d['frame_time_s']:.2f}x)"
                     + (f"; split banks: {_ms(split['frame_time_s'])}" if split else "")))
    st = r.get("image_study") or {}
    rows.append(("continuous model's image difference", "an open question",
                 "answered by the image study (above)" if st.get("status") == "done" else
                 f"not measured here ({st.get('why', 'no study')})"))
    if proto is not None:
        rows.append(("a 128³ prototype next", "planned",
                     f"{proto['vector']['frame_time_s'] * 1e3:.3f} ms per frame at 100 ns on "
                     "the standard view (the 512 x 512 screen sets the ray count)"))
    doc.table(("claim", "paper", "model"), rows)
    doc.p("Assumed values where the paper is silent (RDP set-up 50 ns, LUT 35 ns, VCP node "
          "80 ns, SP 50 ns, FIFO depth 4) are listed with their reasons in "
          "docs/machine-model.md; any of them can be changed with `--set`.")


def reproduction_document(r: dict, bench: Optional[list] = None,
                          bench_files: Optional[list] = None, fmt: str = "png") -> Document:
    """The whole reproduction report."""
    doc = Document("Reproducing Akashi et al.: 25 ms per frame")
    m = r["machine"]
    doc.p(f"Generated by `dse reproduce` (dse {r['tool_version']}). The headline and the "
          "standard view are the event model's (the discrete-event reference), cross-checked "
          "by the closed form; the grids use the exact vector tier or the closed form where "
          "it is exact, as each section says. The machine is "
          f"{r.get('model_source', 'the built-in defaults')}: {m['volume']['n']}^3 voxels, "
          f"a {m['screen']['width']} x {m['screen']['height']} screen and a "
          f"{m['memory']['cycle_ns']:g} ns memory cycle, unless a section says otherwise.")
    r = dict(r, _bench=bench or [], _bench_files=bench_files or [])
    for section in SECTIONS:
        section(doc, r, fmt)
    return doc


def _bench_section(doc: Document, r: dict, fmt: str) -> None:
    _bench(doc, r["_bench"], r["_bench_files"], fmt)


def _claims_section(doc: Document, r: dict, fmt: str) -> None:
    _claims(doc, r)


def _against_rtl_section(doc: Document, r: dict, fmt: str) -> None:
    # From the committed reports/rtl/ results (docs/rtl.md), unless the dict carries them.
    against_rtl(doc, r["rtl"] if "rtl" in r else load_rtl_results())


#: The report's sections, in order.  Each is ``section(doc, r, fmt)``: it adds
#: its blocks to ``doc`` from the result dict ``r`` of
#: :func:`dse.reproduce.compute_reproduction` only.  To add a section, write
#: such a function and insert it here; compute its data with a step in
#: :data:`dse.reproduce.STEPS` (the result's key is the step's key).
SECTIONS = [_headline, _culling, assumptions_section, _interpolation, _sweep, _bench_section,
            _against_rtl_section,
            _claims_section]


def headline(r: dict) -> dict:
    """The answer in a few numbers, from results.json's data (``dse reproduce`` prints it)."""
    m = r["machine"]
    fe = r["full_screen"]["event"]
    ce = r["culled_standard_view"]["event"]
    pixels = m["screen"]["width"] * m["screen"]["height"]
    cycle_s = m["memory"]["cycle_ns"] * 1e-9
    return {"paper_frame_s": PAPER_FRAME_S, "paper_pixels": PAPER_PIXELS,
            "pixels": pixels, "pixels_times_cycle_s": pixels * cycle_s,
            "full_screen_frame_s": fe["frame_time_s"],
            "empty_pipeline_latency_s": fe["latency_s"],
            "full_screen_bottleneck": fe["bottleneck"],
            "culled_frame_s": ce["frame_time_s"], "culled_rays_dispatched":
                ce["rays_dispatched"], "rays_total": ce["rays_total"],
            "culled_bottleneck": ce["bottleneck"],
            "culling_speedup": fe["frame_time_s"] / ce["frame_time_s"]}


def headline_text(r: dict) -> str:
    """The headline as a few lines of text."""
    h = headline(r)
    return "\n".join([
        f"paper:          {_ms(h['paper_frame_s'])} per frame (1/4 Mpixel read as "
        f"{h['paper_pixels']:,} pixels x 100 ns)",
        f"model:          {_ms(h['full_screen_frame_s'])} per full {h['pixels']:,}-pixel frame "
        f"(event model, bottleneck {h['full_screen_bottleneck']})",
        f"why they differ: {h['pixels']:,} x 100 ns = {_ms(h['pixels_times_cycle_s'])}, "
        f"{(h['pixels'] / h['paper_pixels'] - 1) * 100:.2f} % above the paper's 250,000; plus "
        f"{fmt_time(h['empty_pipeline_latency_s'])} for one ray through the empty pipeline",
        f"standard view:  {_ms(h['culled_frame_s'])} with culling "
        f"({h['culled_rays_dispatched']:,} of {h['rays_total']:,} rays dispatched, "
        f"{h['culling_speedup']:.3f}x faster, bottleneck {h['culled_bottleneck']})",
    ])
