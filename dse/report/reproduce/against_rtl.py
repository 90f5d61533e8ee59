"""The reproduction report's section "Against RTL": the register-transfer twin's
committed results beside the event model.

The results are ``reports/rtl/n<N>.json`` (one simulated frame per n, with
Yosys ``synth_ecp5`` resources and the nextpnr-ecp5 Fmax), ``variants.json``
(other configurations, simulated only) and ``fit.json`` (resources fitted per
unit to the part counts), written by ``python -m dse.bench.rtl``, and
``regimes.json`` (the twin against ``dse simulate`` of the same config in each
regime, counters included), written by ``python -m dse.rtl.regimes``.  No
simulation or synthesis runs here, so ``dse reproduce`` stays fast; an
"equal" column says whether the RTL's cycle count is the model's."""

from __future__ import annotations

import json
from pathlib import Path

from ...io.shipped import rtl_results_dir
from ..document.blocks import Document

__all__ = ["against_rtl", "load_rtl_results"]

RTL_DIR = rtl_results_dir()


def load_rtl_results(folder: Path = RTL_DIR) -> dict:
    """``{"runs", "fit", "variants", "regimes"}`` of the committed register-transfer
    results in ``folder`` (default ``reports/rtl/``, or the wheel's copy): every
    readable ``n<N>.json`` by n, ``fit.json`` (None when missing or unreadable),
    ``variants.json`` ([] likewise), ``regimes.json`` (None likewise) and ``ecp5``:
    ``akashi92-ecp5.json``, models/akashi92-ecp5.yaml's own design (None likewise)."""
    folder = Path(folder)
    skip = object()
    runs = [r for f in sorted(folder.glob("n*.json")) if (r := _read_json(f, skip)) is not skip]
    runs.sort(key=lambda r: r.get("n", 0))
    return {"runs": runs, "fit": _read_json(folder / "fit.json"),
            "variants": _read_json(folder / "variants.json", []),
            "regimes": _read_json(folder / "regimes.json"),
            "ecp5": _read_json(folder / "akashi92-ecp5.json")}


def _read_json(path: Path, default=None):
    """``path``'s JSON; ``default`` when it is missing or unreadable."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return default


def _num(x, fmt="{:,}"):
    """``x`` formatted with ``fmt``, or an en dash for None."""
    return "–" if x is None else fmt.format(x)


def _run_row(r: dict) -> tuple:
    """The table row of one committed run ``r``: n, screen, scene, RTL and model cycles and
    whether they are equal, the image difference, the resources, Fmax (routed, or why
    not, or after placement) and the frame time at that clock."""
    s = r.get("synth") or {}
    t = s.get("total") or {}
    fmax = s.get("fmax_mhz")
    est = s.get("fmax_mhz_after_placement")
    nodsp = (r.get("synth_nodsp") or {}).get("fmax_mhz")
    f = fmax or est or nodsp
    frame_ms = (r["cycles"] / f / 1000.0) if f else None
    if fmax:
        fcell = f"{fmax:.1f}"
    elif s.get("pnr_error"):
        dsp = (s.get("utilisation") or {}).get("MULT18X18D")
        why = f"needs {dsp[0]} of {dsp[1]} DSP blocks" if dsp else "does not fit"
        fcell = f"– ({why})" + (f"; {nodsp:.1f} with multipliers in LUTs" if nodsp else "")
    elif est:
        fcell = f"{est:.1f} (after placement)"
    else:
        fcell = "–"
    return (str(r["n"]), f"{r['screen'][0]}x{r['screen'][1]}", r["scene"].split("/")[-1],
            _num(r["cycles"]), _num(r["model_cycles"], "{:,.0f}"),
            "yes" if r["cycles"] == r["model_cycles"] else "NO",
            f"{r['image_max_abs_diff']:g}", _num(t.get("luts")), _num(t.get("ffs")),
            _num(t.get("brams")), _num(t.get("dsps")), fcell, _num(frame_ms, "{:.3f}"))


def _regimes(doc: Document, reg) -> None:
    """The regimes' table from the committed ``regimes.json`` object ``reg`` (nothing
    when None)."""
    if not reg or not reg.get("regimes"):
        return
    doc.p(f"The twin in each regime against `dse simulate` of the same config "
          f"(`{reg['model']}` with the overrides of each regime, "
          f"{reg['screen'][0]} x {reg['screen'][1]} screens; `{reg['command']}`, "
          "`reports/rtl/regimes.json`): the model is the user's model in the twin's clock, "
          "nothing read back from the simulation; \"counters\" compares every unit's busy, "
          "starved and blocked clocks, rays in and out and each FIFO's largest occupancy; "
          "the bottleneck the model names (the busiest unit) and the one the counters show "
          "(the unit furthest downstream with no starved clock after its first ray).")
    doc.table(("n", "model", "regime", "RTL cycles", "model cycles", "equal", "counters",
               "image max diff", "bottleneck (model)", "bottleneck (counters)"),
              [(str(e["n"]), e["interpolation"], e["name"], _num(e["cycles"]),
                _num(e["model_cycles"], "{:,.0f}"),
                "yes" if e["cycles"] == e["model_cycles"] else "NO",
                "equal" if e["units_equal"] else "DIFFERENT",
                f"{e['image_max_abs_diff']:g}", e["bottleneck_model"], e["bottleneck_rtl"])
               for e in reg["regimes"]])


def _ecp5(doc: Document, e: dict | None) -> None:
    """A paragraph on models/akashi92-ecp5.yaml's own design (``akashi92-ecp5.json``):
    its frame against the model, its resources, each placer seed's routed Fmax and
    whether the median meets the file's clock."""
    from ...rtl.run import clock_met
    if not e or not e.get("synth"):
        return
    s = e["synth"]
    t = s["total"]
    seeds = s.get("seeds") or [{"seed": 1, "fmax_mhz": s.get("fmax_mhz")}]
    med = s.get("median_mhz", s.get("fmax_mhz"))
    mhz = 1000.0 / e["clock_ns"]
    met = clock_met(med, e["clock_ns"])
    doc.p(f"`models/akashi92-ecp5.yaml`'s own design (n = {e['n']}, "
          f"{e['screen'][0]} x {e['screen'][1]}, `python -m dse.bench.rtl --ecp5`, "
          f"`reports/rtl/akashi92-ecp5.json`): {e['cycles']:,} RTL cycles against "
          f"{e['model_cycles']:,.0f} of the model "
          f"({'equal' if e['cycles'] == e['model_cycles'] else 'DIFFERENT'}), image max "
          f"diff {e['image_max_abs_diff']:g}; {t['luts']:,} LUT4s, {t['ffs']:,} FFs, "
          f"{t['brams']} BRAMs, {t['dsps']} DSPs; routed Fmax "
          + ", ".join(f"{_num(x['fmax_mhz'], '{:.2f}')} (seed {x['seed']})" for x in seeds)
          + f", median {_num(med, '{:.2f}')} MHz: its clock of {e['clock_ns']:g} ns "
          f"({mhz:g} MHz) {'is met' if met else 'is NOT met'}.")


def against_rtl(doc: Document, res: dict) -> None:
    """Append the section "Against RTL" to ``doc`` from :func:`load_rtl_results`'s dict
    ``res``: the regimes' table, a table of each run (cycles against the model's,
    image difference, resources and Fmax), the simulated variants, and the resource fit
    with its hold-out error; a sentence when there is no run."""
    doc.h2("Against RTL")
    _regimes(doc, res.get("regimes"))
    runs = res.get("runs") or []
    if not runs:
        doc.p("No register-transfer results were found (`python -m dse.bench.rtl` writes "
              "them to `reports/rtl/`; docs/rtl.md).")
        return
    doc.p("The machine built as register-transfer logic (Amaranth, `dse/rtl/`), one frame "
          "simulated per n with the fixed-point settings of docs/rtl.md, beside the model "
          "cycles each result file records; the image "
          "against the emulator in the same fixed-point configuration; resources from Yosys "
          "`synth_ecp5` and Fmax from nextpnr-ecp5 (LFE5U-85F). From the committed "
          "`reports/rtl/n<N>.json`.")
    rows = [_run_row(r) for r in runs]
    doc.table(("n", "screen", "scene", "RTL cycles", "model cycles", "equal",
               "image max diff", "LUT4s", "FFs", "BRAMs", "DSPs", "Fmax (MHz)",
               "frame at Fmax (ms)"), rows)
    _ecp5(doc, res.get("ecp5"))
    variants = res.get("variants") or []
    if variants:
        doc.p("Other configurations, simulated only (32 x 32 screens, the scenes above; "
              "`python -m dse.bench.rtl --variants`, `reports/rtl/variants.json`):")
        doc.table(("n", "configuration", "nodes", "RTL cycles", "model cycles", "equal",
                   "image max diff", "rays"),
                  [(str(v["n"]), v["name"], str(v["nodes"]), _num(v["cycles"]),
                    _num(v["model_cycles"], "{:,.0f}"),
                    "yes" if v["cycles"] == v["model_cycles"] else "NO",
                    f"{v['image_max_abs_diff']:g}", _num(v["rays_dispatched"]))
                   for v in variants])
    fit = res.get("fit")
    if fit:
        worst = max(f[k]["max_rel_error"] for f in fit["units"].values()
                    for k in ("luts", "ffs", "brams", "dsps"))
        tot = fit.get("total_max_rel_error")
        tot_txt = ("; of the totals at the measured n: " + ", ".join(
            f"{tot[r]:.1%} ({r})" for r in ("luts", "ffs", "brams", "dsps"))) if tot else ""
        doc.p(f"Resources fitted per unit to the part-count laws over n = "
              f"{', '.join(str(n) for n in fit['n'])} (largest relative residual of a unit "
              f"{worst:.1%}{tot_txt}); `dse simulate --json` reports the fit as "
              "`cost.fpga_luts`, `fpga_ffs`, `fpga_brams`, `fpga_dsps` (docs/rtl.md says how "
              "far it extrapolates).")
        h = fit.get("holdout")
        if h:
            doc.p(f"The extrapolation measured: fitted on n = {', '.join(map(str, h['fit_n']))} "
                  f"only, the fit predicts n = {h['n']}'s totals with errors of "
                  + ", ".join(f"{h['rel_error'][r]:+.1%} ({r})"
                              for r in ("luts", "ffs", "brams", "dsps")) + ".")
