"""The reproduction report's sections on the headline, culling, the benchmark and the
paper's claims.

Each is ``section(doc, r, fmt)`` over the dict ``r`` of
:func:`dse.report.reproduce.run.compute_reproduction` only, and reads:

* the headline: ``r["machine"]`` (screen, memory cycle), ``r["full_screen"]``
  (event and closed form), ``r["culled_standard_view"]``, ``r["vcp_levels"]``
  and the traced ``r["_windows"]``;
* culling: the two event frames and ``r["scenes"]`` / ``r["scenes_skipped"]``;
* the benchmark: ``r["_bench"]`` and ``r["_bench_files"]``, which
  :func:`~dse.report.reproduce.compose.reproduction_document` adds;
* the claims: the full-screen result (its cost counts are the model's),
  ``r["interpolation"]``, ``r["image_study"]`` and the n = 128 cell of
  ``r["sweep"]``.

Times are written in ms with 6 decimals (:func:`fmt_ms`), so the report's
26.215255 ms is the event model's frame to the picosecond."""

from __future__ import annotations

from ..document import Document
from ..exploration.appendix import bench_table
from ..figures import bench_figure, gantt_figure
from ..text import fmt_time
from .figures import bars_figure, headline_figure
from .paper import PAPER_FRAME_S, PAPER_PIXELS

__all__ = ["fmt_ms", "headline_section", "culling_section", "bench_section", "claims_section"]


def fmt_ms(s: float) -> str:
    """Seconds as ms with 6 decimals (``26.215255 ms``)."""
    return f"{s * 1e3:.6f} ms"


def headline_section(doc: Document, r: dict, fmt: str) -> None:
    """The headline: the paper's arithmetic beside the model's frame (a table), why 26.2144
    ms and not 25 ms, a bar chart and the pipeline of the paper's machine ray by ray
    (when the dict has the traced windows)."""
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
                                  f"{fmt_ms(pixels * cycle_s)}"),
        ("one ray's latency through the empty pipeline", fmt_time(fe["latency_s"])),
        ("modelled frame, event model", fmt_ms(fe["frame_time_s"])),
        ("modelled frame, closed form", f"{fmt_ms(fa['frame_time_s'])} (relative difference "
                                        f"{r['full_screen']['rel_diff']:.1e})"),
        ("initiation interval", fmt_time(fe["initiation_interval_s"])),
        ("bottleneck", fe["bottleneck"]),
        ("paper's figure", fmt_ms(PAPER_FRAME_S)),
    ], align=("l", "l"))
    doc.p(f"**Why 26.2144 ms and not 25 ms.** 512 x 512 = {pixels:,} pixels, and "
          f"{pixels:,} x 100 ns = {fmt_ms(pixels * cycle_s)}. The paper writes the pixel count as "
          f"1/4 Mpixel and multiplies as if 1/4 M were {PAPER_PIXELS:,} (decimal mega): "
          f"{PAPER_PIXELS:,} x 100 ns = 25 ms, {(pixels / PAPER_PIXELS - 1) * 100:.2f} % short. "
          "The machine itself needs one memory cycle per ray in the PVM, its slowest unit, so "
          "the model's frame is (rays - 1) x 100 ns plus one ray's latency through the pipeline "
          f"(RDP set-up, memory, LUT, the VCP tree's {r['vcp_levels']} levels, "
          f"SP): {fmt_ms(fe['frame_time_s'])}.")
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


def culling_section(doc: Document, r: dict, fmt: str) -> None:
    """Ray culling on the standard view (event model) and on every committed scene whose
    size needs no volume file, culling on against off, with a bar chart."""
    fe = r["full_screen"]["event"]
    ce = r["culled_standard_view"]["event"]
    doc.h2("Ray culling on the standard view")
    doc.p("The standard view (docs/conventions.md) sees the whole 512^3 volume obliquely. The "
          "RDP sends only the rays that meet the volume's box:")
    doc.table(("", "rays dispatched", "frame time", "frames/s", "bottleneck"), [
        ("culling off", f"{fe['rays_dispatched']:,}", fmt_ms(fe["frame_time_s"]),
         f"{fe['frames_per_s']:.2f}", fe["bottleneck"]),
        ("culling on", f"{ce['rays_dispatched']:,}", fmt_ms(ce["frame_time_s"]),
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
                         fmt_ms(s["frame_off_s"]), fmt_ms(s["frame_on_s"]),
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


def bench_section(doc: Document, r: dict, fmt: str) -> None:
    """The benchmark: where it came from, :func:`~dse.report.exploration.appendix.bench_table`
    and the run time against error figure; a sentence when no benchmark was found."""
    bench, files = r["_bench"], r["_bench_files"]
    doc.h2("Benchmark: run time against error")
    if not bench:
        doc.p("No benchmark results were found (`dse bench` writes them to `reports/bench/`); "
              "`docs/tiers.md` gives each tier's error.")
        return
    doc.p("From " + ", ".join(f"`{f}`" for f in files) + ": each fidelity tier's run time "
          "against its error relative to the event model.")
    bench_table(doc, bench)
    doc.figure(bench_figure(bench, "bench", "Run time against relative error per tier "
                            "(log-log).", fmt))


def claims_section(doc: Document, r: dict, fmt: str) -> None:
    """What the paper claims and what the model measures, a table: the frame, pixels per
    cycle, culling, the memory and the part counts (the model's, as the full-screen
    result carries them), the continuous model, the image question and the 128³
    prototype."""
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
        ("full 512 x 512 frame", "25 ms", fmt_ms(fe["frame_time_s"])),
        ("pixels per memory cycle (steady state)", "1",
         f"{cycle_s / fe['initiation_interval_s']:.3f} (one ray every "
         f"{fmt_time(fe['initiation_interval_s'])})"),
        ("culling makes the frame shorter", "yes",
         f"{fmt_ms(ce['frame_time_s'])} on the standard view"),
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
                                f"banks: {fmt_ms(c['frame_time_s'])} "
                                f"({c['frame_time_s'] / d['frame_time_s']:.2f}x)"
                     + (f"; split banks: {fmt_ms(split['frame_time_s'])}" if split else "")))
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
