"""The reproduce report's sections on what the RDP's culling and the assumed unit times
move (docs/machine-model.md): a culling table and an assumptions tornado.

``compute_assumptions`` runs the vector tier (exact for every configuration; one ray
stream per view, shared by every variant) and returns plain numbers for results.json;
``assumptions_section`` writes the two sections into the report document.
"""

from __future__ import annotations

from typing import Callable

from .figures import tornado_figure

__all__ = ["compute_assumptions", "assumptions_section"]

#: Per-pixel test times of the culling table (ns), cull_mode: pixels.
PIXEL_TEST_NS = (0, 10, 25, 50)
#: The assumed unit times and depths (docs/machine-model.md), varied x0.5 and x2.
TORNADO_KEYS = ("rdp.ray_setup_ns", "rdp.span_setup_ns", "rdp.pixel_test_ns",
                "lut.latency_ns", "vcp.node_latency_ns", "sp.pixel_ns", "fifo.rdp_pvm",
                "fifo.pvm_lut", "fifo.lut_vcp", "fifo.vcp_sp")
FACTORS = (0.5, 2.0)


def _run(cfg, stream) -> dict:
    """The vector tier's frame time, bottleneck, rays dispatched and RDP and PVM busy times of
    ``cfg`` on ``stream``."""
    from ...machine.timing import machine_timing
    from ...tiers.dispatch import run_tier
    r = run_tier("vector", machine_timing(cfg), stream).to_json()
    busy = {u: r["units"][u]["busy_s"] for u in ("rdp", "pvm")}
    return {"frame_time_s": r["frame_time_s"], "bottleneck": r["bottleneck"],
            "rays_dispatched": r["rays_dispatched"], "rdp_busy_s": busy["rdp"],
            "pvm_busy_s": busy["pvm"]}


def _scaled(cfg_dict: dict, key: str, factor: float):
    """The value of dotted ``key`` in ``cfg_dict`` times ``factor`` (a FIFO depth rounded, at least
    1)."""
    sec, name = key.split(".")
    value = cfg_dict[sec][name]
    new = max(1, int(round(value * factor))) if sec == "fifo" else value * factor
    return new


def compute_assumptions(variant: Callable, say: Callable[[str], None] = lambda m: None
                        ) -> dict:
    """The culling table and the assumptions tornado of the standard view, as plain
    numbers for results.json; ``variant(**over)`` builds a config from the report's
    machine (:func:`dse.report.reproduce.run.compute_reproduction` passes it), ``say``
    gets a progress line.

    Returns ``full_screen`` (culling off), ``culling`` (one row per pixel test time
    of :data:`PIXEL_TEST_NS` and one for spans, with the speed-up against the full
    screen), ``rdp_crossing`` (the pixel test and span set-up times at which the
    RDP's work passes the PVM's), ``standard``, ``tornado`` (each of
    :data:`TORNADO_KEYS` halved and doubled on both views, largest change first) and
    the rays dispatched of all pixels."""
    from ...geometry.view import resolve_geometry
    from ...machine.dispatch import ray_stream
    say("culling modes and assumptions (vector tier) ...")
    base_on, base_off = variant(rdp__culling=True), variant(rdp__culling=False)
    s_on = ray_stream(base_on, resolve_geometry(base_on, None))
    s_off = ray_stream(base_off, resolve_geometry(base_off, None))
    full = _run(base_off, s_off)
    rows = []
    for t in PIXEL_TEST_NS:
        r = _run(variant(rdp__culling=True, rdp__cull_mode="pixels", rdp__pixel_test_ns=t),
                 s_on)
        rows.append({"mode": "pixels", "unit_ns": t, **r})
    spans = _run(base_on, s_on)
    rows.append({"mode": "spans", "unit_ns": base_on.rdp.span_setup_ns, **spans})
    for row in rows:
        row["speed_up"] = full["frame_time_s"] / row["frame_time_s"]
    c, s = base_on.memory.cycle_ns, base_on.rdp.ray_setup_ns
    d, pixels, rows_h = s_on.dispatched, s_on.pixels, base_on.screen.height
    # The RDP's work passes the PVM's (d x cycle) at these unit times (closed form).
    crossing = {"pixel_test_ns": d * (c - s) / pixels, "span_setup_ns": d * (c - s) / rows_h}
    data = base_on.model_dump(mode="json")
    tornado = []
    for key in TORNADO_KEYS:
        sec, name = key.split(".")
        entry = {"key": key, "value": data[sec][name], "views": {}}
        for view, base, stream, ref in (("standard", base_on, s_on, spans),
                                        ("full_screen", base_off, s_off, full)):
            out = {}
            for f in FACTORS:
                v = _scaled(data, key, f)
                r = _run(variant(rdp__culling=base.rdp.culling, **{f"{sec}__{name}": v}),
                         stream)
                out[f"x{f:g}"] = {"value": v, "frame_time_s": r["frame_time_s"],
                                  "delta_s": r["frame_time_s"] - ref["frame_time_s"],
                                  "bottleneck": r["bottleneck"]}
            entry["views"][view] = out
        tornado.append(entry)
    tornado.sort(key=lambda e: (-max(abs(v["delta_s"]) for v in e["views"]["standard"].values()),
                                e["key"]))
    return {"full_screen": full, "culling": rows, "rdp_crossing": crossing,
            "standard": spans, "tornado": tornado, "rays_dispatched": d, "pixels": pixels}


def _ms(s: float) -> str:
    """Seconds as ms with 4 decimals."""
    return f"{s * 1e3:.4f} ms"


def _us(s: float) -> str:
    """Seconds as a signed change in us with 3 decimals."""
    return f"{s * 1e6:+.3f} us"


def assumptions_section(doc, r: dict, fmt: str = "png") -> None:
    """The sections "What culling costs the RDP" (the culling table and where the RDP
    becomes the bottleneck) and "What each assumption moves" (the tornado table and
    figure), from ``r["assumptions"]``; nothing when the step did not run."""
    a = r.get("assumptions")
    if not a:
        return
    full, rows = a["full_screen"], a["culling"]
    doc.h2("What culling costs the RDP")
    doc.p("The RDP culls by spans (the default: one span set-up per scanline, the pixels "
          "outside the span never visited) or tests every pixel (`rdp.cull_mode: pixels`, "
          "`rdp.pixel_test_ns` per pixel); docs/machine-model.md gives both rules and why "
          "spans is the default. Standard view, vector tier (exact); speed-up against the "
          f"full screen without culling ({_ms(full['frame_time_s'])}):")
    doc.table(("cull mode", "unit time", "frame time", "speed-up", "RDP busy", "PVM busy",
               "bottleneck"),
              [(x["mode"], f"{x['unit_ns']:g} ns {'a pixel' if x['mode'] == 'pixels' else 'a row'}",
                _ms(x["frame_time_s"]), f"{x['speed_up']:.3f}x", _ms(x["rdp_busy_s"]),
                _ms(x["pvm_busy_s"]), x["bottleneck"]) for x in rows])
    cr = a["rdp_crossing"]
    doc.p(f"With {a['rays_dispatched']:,} of {a['pixels']:,} pixels dispatched, the RDP's work "
          f"(every pixel's test and every ray's set-up) passes the PVM's at a test of "
          f"{cr['pixel_test_ns']:.2f} ns a pixel: above it the RDP is the bottleneck and "
          "culling buys less and less (below it the bursts of culled pixels already cost "
          "frame time the FIFOs cannot hide). Spans would take "
          f"{cr['span_setup_ns']:,.0f} ns a row to do the same.")
    doc.h2("What each assumption moves")
    doc.p("Every unit time the paper does not give, and every FIFO depth, halved and "
          "doubled (depths rounded, at least 1) on the standard view with culling "
          f"({_ms(a['standard']['frame_time_s'])}) and on the full screen without "
          f"({_ms(full['frame_time_s'])}); the change of the frame time, largest first "
          "(vector tier, exact). `rdp.pixel_test_ns` moves nothing under the default "
          "`cull_mode: spans`; the culling table above shows what it does with `pixels`.")
    body = []
    for e in a["tornado"]:
        st, fs = e["views"]["standard"], e["views"]["full_screen"]
        body.append((f"`{e['key']}`", f"{e['value']:g}",
                     f"{_us(st['x0.5']['delta_s'])} / {_us(st['x2']['delta_s'])}",
                     f"{st['x0.5']['bottleneck']} / {st['x2']['bottleneck']}",
                     f"{_us(fs['x0.5']['delta_s'])} / {_us(fs['x2']['delta_s'])}",
                     f"{fs['x0.5']['bottleneck']} / {fs['x2']['bottleneck']}"))
    doc.table(("assumption", "value", "standard view: x0.5 / x2", "bottleneck",
               "full screen: x0.5 / x2", "bottleneck"), body)
    doc.figure(tornado_figure(a["tornado"], "standard", "tornado-standard",
                              "Frame-time change on the standard view when each assumed "
                              "value is halved (blue) or doubled (orange), largest first.",
                              fmt))
