"""The register-transfer twin at n = 4, 8, 16 and 32: simulation (cycles against the
model, image against the emulator), full synthesis and place-and-route, and the resource
fit.  Writes reports/rtl/n<N>.json (each ``dse rtl --synth`` result) and
reports/rtl/fit.json; prints a table.  Slow (synthesis at n = 32 takes many minutes).

    python -m dse.bench.rtl                 # n = 4 8 16 32
    python -m dse.bench.rtl --n 16 32       # some of them
    python -m dse.bench.rtl --fit-only      # refit from the committed n<N>.json
    python -m dse.bench.rtl --check         # every committed design's Verilog hash again
    python -m dse.bench.rtl --fmax          # Fmax at n = 8, 16 x VCP stages 1, 2, 3 x 3 seeds
    python -m dse.bench.rtl --ecp5          # models/akashi92-ecp5.yaml's own design, 3 seeds
    python -m dse.bench.rtl --rounding      # the node's rounding, b = 1 ... 16, exhaustively

The committed designs are models/akashi92.yaml at volume.n = n on a 32 x 32 screen (the
scene per n in SCENES), the RDP testing every pixel in scanline order (PINNED), the
twin's fixed-point defaults; ``--variants`` simulates the VARIANTS at n = 8 and 16 into
reports/rtl/variants.json.  One mode a run, then the fit is refreshed (but for --check):

* (none) -- simulate, synthesise and place and route each n (``--no-synth``: simulate
  only, keeping the committed synthesis of the same Verilog; ``--pnr-n``: route only
  these n);
* ``--synth-only`` (``--nodsp``: multipliers in LUTs) -- synthesis beside the committed
  simulation;
* ``--collect WORK`` / ``--restat WORK`` -- results of runs in WORK/ (a simulation whose
  synthesis had not finished; the Yosys statistics read again) into reports/rtl/;
* ``--markdown`` -- print docs/rtl.md's tables.

Every n<N>.json and variants.json row carries ``verilog_sha256``
(:func:`dse.rtl.run.verilog_sha256`), which ties a synthesis to its simulation: a change
of the hardware, or of the names Amaranth gives its signals, changes it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from ..config import load_machine, load_scene, parse_overrides
from ..io.volume import read_scene_volume
from ..rtl import SCENES_DIR
from ..report.reproduce.against_rtl import load_rtl_results
from ..rtl.fit import fit_resources, holdout
from ..rtl.run import run_twin, twin_defaults, verilog_sha256, write_json

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "reports" / "rtl"
MODEL = ROOT / "models" / "akashi92.yaml"
ECP5_MODEL = ROOT / "models" / "akashi92-ecp5.yaml"
#: Scene per n: a volume that fills the machine where one is shipped (the sphere at 32).
SCENES = {4: "rtl-parallel.yaml", 8: "rtl-blobs.yaml", 16: "rtl-blobs16.yaml",
          32: "rtl-sphere.yaml"}
SCREEN = 32
#: The RDP the committed results are of: a test per pixel, in scanline order (the RDP of
#: models/akashi92-ecp5.yaml; models/akashi92.yaml's default culls by spans).
PINNED = ("rdp.cull_mode=pixels", "rdp.order=scanline",
          # The twin's clock, 50 ns (models/akashi92-ecp5.yaml): the paper's 100 ns memory
          # 2 clocks, its RDP and SP times 1; a LUT read and a VCP level 1 clock.
          "rtl.clock_ns=50", "lut.latency_ns=50", "vcp.node_latency_ns=50")


#: Other configurations simulated (no synthesis) at n = 8 and 16 by ``--variants``, into
#: reports/rtl/variants.json: (name, the --set values beyond the pinned ones, n -> more).
VARIANTS = (
    ("spans", ("rdp.cull_mode=spans",), {}),
    ("continuous", ("vmu.interpolation=continuous",), {}),
    ("continuous, split banks", ("vmu.interpolation=continuous", "vmu.split_banks=true"), {}),
    ("folded (n/4 nodes), 2-stage VCP nodes", ("vcp.node_pipeline_stages=2",
                                                "vcp.node_latency_ns=100"),
     {8: ("vmu.nodes=2",), 16: ("vmu.nodes=4",)}),
    ("continuous, folded (n/4 nodes), spans, 1-ray FIFOs",
     ("vmu.interpolation=continuous", "rdp.cull_mode=spans", "fifo.rdp_pvm=1",
      "fifo.pvm_lut=1", "fifo.lut_vcp=1", "fifo.vcp_sp=1"),
     {8: ("vmu.nodes=2",), 16: ("vmu.nodes=4",)}),
)
VARIANT_N = (8, 16)


def _inputs(n: int, screen: int, extra: tuple = ()):
    """(cfg, defaults applied, scene path, scene, volume) of the committed design at ``n``
    on a ``screen`` x ``screen`` screen, with the PINNED RDP and ``extra`` --set values."""
    # Of two --set values of one key the last wins: a variant's rdp.cull_mode
    # replaces the pinned one.
    over = parse_overrides([f"volume.n={n}", f"screen.width={screen}",
                            f"screen.height={screen}", *PINNED, *extra])
    cfg, applied = twin_defaults(load_machine(MODEL, over), {k for k, _ in over})
    path = SCENES_DIR / SCENES[n]
    scene = load_scene(path)
    vol = read_scene_volume(scene, str(path), path.parent)
    return cfg, applied, path, scene, vol


def synth_one(n: int, screen: int, work: Path, pnr: bool = True, nodsp: bool = False) -> dict:
    """Synthesis (and place and route) of the design ``run_one`` simulates, without the
    simulation: the ``synth`` part of its rtl.json, with the Verilog's SHA-256."""
    from ..rtl.run import elaborate, synthesize_design
    cfg, _applied, path, scene, vol = _inputs(n, screen)
    t0 = time.perf_counter()
    p, _emu, _cam, vtext = elaborate(cfg, scene, vol, f"models/scenes/{SCENES[n]}")
    print(f"  n={n}: elaborated in {time.perf_counter() - t0:.0f} s; synthesising",
          file=sys.stderr, flush=True)
    t1 = time.perf_counter()
    s = synthesize_design(p, vtext, work / f"n{n}" / ("synth-nodsp" if nodsp else "synth"),
                          place_and_route=pnr, nodsp=nodsp)
    s["wall_s"] = round(time.perf_counter() - t1, 1)
    return s


def run_one(n: int, screen: int, synth: bool, work: Path, pnr: bool = True) -> dict:
    """``dse rtl`` (with ``synth``: --synth; ``pnr``: place and route too) of the committed
    design at ``n`` in work/n<N>/: its rtl.json object with the wall time and the command."""
    cfg, applied, path, scene, vol = _inputs(n, screen)
    t0 = time.perf_counter()
    res = run_twin(cfg, scene, vol, f"models/scenes/{SCENES[n]}", path.parent, work / f"n{n}",
                   synth=synth, applied=applied, place_and_route=pnr,
                   progress=lambda m: print(f"  n={n}: {m}", file=sys.stderr, flush=True))
    res["wall_s"] = round(time.perf_counter() - t0, 1)
    res["command"] = command(n, screen, synth)
    return res


def run_variant(n: int, screen: int, name: str, extra: tuple, work: Path) -> dict:
    """The variant ``name`` of VARIANTS (``extra``: its --set values at ``n``) simulated in
    work/variants/: the part of its rtl.json that reports/rtl/variants.json keeps, with
    its name and command."""
    cfg, applied, path, scene, vol = _inputs(n, screen, extra)
    slug = "".join(ch if ch.isalnum() else "-" for ch in name).strip("-")
    folder = work / "variants" / f"n{n}-{slug}"
    res = run_twin(cfg, scene, vol, f"models/scenes/{SCENES[n]}", path.parent, folder,
                   applied=applied,
                   progress=lambda m: print(f"  n={n} {name}: {m}", file=sys.stderr, flush=True))
    keep = ("cycles", "model_cycles", "cycles_match", "image_max_abs_diff", "rays_dispatched",
            "n", "nodes", "passes", "screen", "scene", "unit_clocks", "units_equal",
            "fifos_equal", "equal", "bottleneck_model", "bottleneck_rtl", "sim_wall_s",
            "verilog_sha256")
    out = {k: res[k] for k in keep}
    out["name"] = name
    out["command"] = command(n, screen, False, extra)
    return out


def markdown_tables(runs: list, fit: dict | None, variants: list = ()) -> str:
    """The tables of docs/rtl.md from the committed results: ``runs`` (n<N>.json), the
    resource ``fit`` (fit.json, or None) and the ``variants`` (variants.json), as Markdown."""
    f = lambda x, spec="{:,}": "–" if x is None else spec.format(x)   # noqa: E731
    out = ["| n | scene | screen | RTL cycles | model cycles | image max diff | rays "
           "| simulation (clocks/s) |", "|---:|---|---|---:|---:|---:|---:|---:|"]
    for r in runs:
        out.append(f"| {r['n']} | {r['scene'].split('/')[-1][:-5]} | {r['screen'][0]} × "
                   f"{r['screen'][1]} | {f(r['cycles'])} | {f(r['model_cycles'], '{:,.0f}')} "
                   f"| {r['image_max_abs_diff']:g} | {r['rays_dispatched']} "
                   f"| {f(r.get('sim_clocks_per_s'), '{:,.0f}')} |")
    out += ["", "| n | unit | LUT4s | FFs | BRAMs | DSPs |", "|---:|---|---:|---:|---:|---:|"]
    for r in runs:
        s = r.get("synth")
        if not s:
            continue
        for u in ("rdp", "pvm", "lut", "vcp", "sp", "fifo"):
            v = s["units"][u]
            out.append(f"| {r['n']} | {u.upper() if u != 'fifo' else 'FIFOs'} | {f(v['luts'])} "
                       f"| {f(v['ffs'])} | {f(v['brams'])} | {f(v['dsps'])} |")
        t = s["total"]
        out.append(f"| {r['n']} | **total** | **{f(t['luts'])}** | **{f(t['ffs'])}** "
                   f"| **{f(t['brams'])}** | **{f(t['dsps'])}** |")
    out += ["", "| n | Fmax routed (MHz) | after placement (MHz) | synthesis + place and route (s) "
            "| note |", "|---:|---:|---:|---:|---|"]
    for r in runs:
        for key, label in (("synth", ""), ("synth_nodsp", " (-nodsp)")):
            s = r.get(key)
            if s:
                note = s.get("pnr_error") or s.get("note", "")
                over = [f"{k} {u[0]} of {u[1]}" for k, u in (s.get("utilisation") or {}).items()
                        if u[0] > u[1]]
                if note and over:
                    note = "does not fit the device: " + ", ".join(over)
                if key == "synth_nodsp":
                    t = s["total"]
                    comb = (s.get("utilisation") or {}).get("TRELLIS_COMB")
                    fill = f" ({comb[0] / comb[1]:.0%} of the logic cells)" if comb else ""
                    note = "; ".join(x for x in (f"multipliers in LUTs: {t['luts']:,} LUT4s"
                                                 f"{fill}, {t['dsps']} DSPs", note) if x)
                out.append(f"| {r['n']}{label} | {f(s.get('fmax_mhz'), '{:.2f}')} "
                           f"| {f(s.get('fmax_mhz_after_placement'), '{:.2f}')} "
                           f"| {f(s.get('wall_s'), '{:,.0f}')} | {note} |")
    if variants:
        out += ["", "| n | configuration | nodes | RTL cycles | model cycles | image max diff "
                "| rays |", "|---:|---|---:|---:|---:|---:|---:|"]
        for v in variants:
            out.append(f"| {v['n']} | {v['name']} | {v['nodes']} | {f(v['cycles'])} "
                       f"| {f(v['model_cycles'], '{:,.0f}')} | {v['image_max_abs_diff']:g} "
                       f"| {v['rays_dispatched']} |")
    if fit and "holdout" in fit:
        h = fit["holdout"]
        out += ["", f"| n = {h['n']} | predicted from n = {', '.join(map(str, h['fit_n']))} "
                "| measured | error |", "|---|---:|---:|---:|"]
        for r in ("luts", "ffs", "brams", "dsps"):
            out.append(f"| {r} | {f(h['predicted'][r])} | {f(h['measured'][r])} "
                       f"| {h['rel_error'][r]:+.1%} |")
    if fit:
        out += ["", "| unit | law x | LUT4s a + b x | FFs a + b x | BRAMs a + b x | DSPs a + b x |",
                "|---|---|---|---|---|---|"]
        for u, v in fit["units"].items():
            cells = [f"{v[k]['a']:.1f} + {v[k]['b']:.2f} x ({v[k]['max_rel_error']:.1%})"
                     for k in ("luts", "ffs", "brams", "dsps")]
            out.append(f"| {u} | {v['law']} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def command(n: int, screen: int, synth: bool, extra: tuple = ()) -> str:
    """The ``dse rtl`` command that gives the result of the design at ``n`` on a
    ``screen`` x ``screen`` screen (with ``extra`` --set values; ``synth``: --synth)."""
    return (f"dse rtl models/akashi92.yaml --scene models/scenes/{SCENES[n]} "
            f"--set volume.n={n} --set screen.width={screen} "
            f"--set screen.height={screen} "
            + "".join(f"--set {kv} " for kv in (*PINNED, *extra))
            + f"--out DIR{' --synth' if synth else ''}")


def _write(n: int, r: dict) -> None:
    """Write ``r`` as reports/rtl/n<N>.json."""
    write_json(OUT / f"n{n}.json", r)


def _read(n: int) -> dict:
    """reports/rtl/n<N>.json, or {} when there is none."""
    f = OUT / f"n{n}.json"
    return json.loads(f.read_text()) if f.exists() else {}


def _keep_synthesis(r: dict, prev: dict) -> None:
    """Give the simulation ``r`` the committed synthesis results of ``prev`` (reports/rtl's
    n<N>.json) that are of the same design (``verilog_sha256``) and that ``r`` lacks."""
    for key in ("synth", "synth_nodsp"):
        old = prev.get(key)
        if key not in r and old and old.get("verilog_sha256") == r.get("verilog_sha256"):
            r[key] = old


def _parser() -> argparse.ArgumentParser:
    """The command line of ``python -m dse.bench.rtl`` (one mode a run; see main)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[4, 8, 16, 32])
    ap.add_argument("--screen", type=int, default=SCREEN)
    ap.add_argument("--no-synth", action="store_true")
    ap.add_argument("--pnr-n", type=int, nargs="*", default=None,
                    help="place and route (Fmax) only these n (default: all)")
    ap.add_argument("--fit-only", action="store_true")
    ap.add_argument("--markdown", action="store_true",
                    help="print docs/rtl.md's tables from the committed results (with --fit-only)")
    ap.add_argument("--collect", metavar="WORK", nargs="+",
                    help="copy WORK/n<N>/rtl.json (and its Yosys statistics) into reports/rtl/")
    ap.add_argument("--restat", metavar="WORK", nargs="+",
                    help="re-read the Yosys statistics kept in WORK/n<N>/synth/stat.json "
                         "(and the design hash beside it) into reports/rtl/n<N>.json "
                         "(after a change of the parser)")
    ap.add_argument("--variants", action="store_true",
                    help="simulate the other configurations (continuous, split banks, spans, "
                         "folded, pipelined, 1-ray FIFOs) at n = 8 and 16 into "
                         "reports/rtl/variants.json (no synthesis)")
    ap.add_argument("--synth-only", action="store_true",
                    help="synthesise (and place and route) without simulating; the result "
                         "goes into reports/rtl/n<N>.json's synth, beside its simulation")
    ap.add_argument("--nodsp", action="store_true",
                    help="with --synth-only: multipliers in LUTs (synth_ecp5 -nodsp), into "
                         "n<N>.json's synth_nodsp (for a design with more products than the "
                         "device's 156 DSP blocks)")
    ap.add_argument("--check", action="store_true",
                    help="elaborate every committed design again and compare its "
                         "verilog_sha256 with reports/rtl's (exit 1 when one differs); "
                         "writes nothing")
    studies = {
        "--fmax": "the Fmax study: --fmax-n machines x --fmax-stages VCP stages a level, one "
                  "synthesis each, place and route per --seeds placer seed, into "
                  "reports/rtl/fmax.json (no simulation, no refit)",
        "--ecp5": "models/akashi92-ecp5.yaml's own design: dse rtl --synth of that file "
                  "on models/scenes/rtl-blobs.yaml (in WORK/ecp5; a synthesis there of the "
                  "same design is reused), then place and route per further --seeds "
                  "placer seed, into reports/rtl/akashi92-ecp5.json",
        "--rounding": "check the VCP node's rounding by 2^b - 1 exhaustively for every word "
                      "width b = 1 ... 16 (exit 1 when it fails); writes nothing"}
    for flag, text in studies.items():
        ap.add_argument(flag, action="store_true", help=text)
    ap.add_argument("--fmax-n", type=int, nargs="+", default=list(FMAX_N))
    ap.add_argument("--retimed", action="store_true",
                    help="with --fmax: the designs built for their clock (rtl.retimed=true)")
    ap.add_argument("--fmax-stages", type=int, nargs="+", default=list(FMAX_STAGES))
    ap.add_argument("--seeds", type=int, nargs="+", default=list(FMAX_SEEDS))
    ap.add_argument("--work", default="/tmp/dse-bench-rtl")
    return ap


def collect(works) -> None:
    """Runs whose synthesis had not finished: their simulation's rtl.json (and the Yosys
    statistics when they are there) from WORK/n<N>/ into reports/rtl/n<N>.json, beside
    the committed synthesis of the same design."""
    from ..rtl.synth import parse_stat
    for work in works:
        for f in sorted(Path(work).glob("n*/rtl.json")):
            n = int(f.parent.name[1:])
            r = json.loads(f.read_text())
            stat = f.parent / "synth" / "stat.json"
            if "synth" not in r and stat.exists():
                r["synth"] = parse_stat(json.loads(stat.read_text()))
                r["synth"]["note"] = "resources only: place and route not run"
            _keep_synthesis(r, _read(n))
            r["command"] = command(n, r["screen"][0], "synth" in r)
            _write(n, r)
            print(f"n={n}: collected {f}")


def restat(works) -> None:
    """The Yosys statistics kept in WORK/n<N>/synth*/stat.json (and the hash of the
    machine.v beside them) read again into reports/rtl/n<N>.json."""
    from ..rtl.synth import parse_stat
    for work in works:
        for stat in sorted(Path(work).glob("n*/synth*/stat.json")):
            n = int(stat.parent.parent.name[1:])
            key = "synth_nodsp" if stat.parent.name == "synth-nodsp" else "synth"
            r = _read(n)
            if key in r:
                r[key].update(parse_stat(json.loads(stat.read_text())))
                h = stat.parent / "verilog_sha256"      # the design simulated
                if h.exists():
                    r[key]["verilog_sha256"] = h.read_text().strip()
                _write(n, r)
                print(f"n={n}: re-read {stat}")


def _variant_designs() -> list:
    """(n, name, the --set values beyond the pinned ones) of every one of VARIANTS at each
    of VARIANT_N, in the order variants.json holds them."""
    return [(n, name, (*sets, *per_n.get(n, ()))) for n in VARIANT_N
            for name, sets, per_n in VARIANTS]


def run_variants(screen: int, work: Path) -> None:
    """Every one of VARIANTS at each of VARIANT_N simulated, into reports/rtl/variants.json."""
    rows = []
    for n, name, extra in _variant_designs():
        r = run_variant(n, screen, name, extra, work)
        rows.append(r)
        print(f"n={n:3d} {name:52s} cycles {r['cycles']:7d} model "
              f"{r['model_cycles']:9.0f} diff {r['image_max_abs_diff']:g} "
              f"sim {r['sim_wall_s']:.0f} s", flush=True)
    write_json(OUT / "variants.json", rows)


def synth_only(ns, screen: int, work: Path, pnr_n, nodsp: bool) -> None:
    """Synthesise (and place and route the n in ``pnr_n``, all when None) each n of ``ns``
    without simulating, into n<N>.json's synth (or synth_nodsp with ``nodsp``)."""
    for n in ns:
        pnr = pnr_n is None or n in pnr_n
        s = synth_one(n, screen, work, pnr, nodsp)
        r = _read(n) or {"n": n}
        if nodsp:
            r["synth_nodsp"] = s
            _write(n, r)
            print(f"n={n:3d} -nodsp luts {s['total']['luts']} fmax {s.get('fmax_mhz')} MHz "
                  f"({s['wall_s']} s)", flush=True)
            continue
        if r.get("verilog_sha256") not in (None, s["verilog_sha256"]):
            s["note"] = ("synthesised from another Verilog than the simulation's "
                         "(the design changed since): run without --synth-only")
        r["synth"] = s
        r["command"] = command(n, screen, True)
        _write(n, r)
        t = s["total"]
        print(f"n={n:3d} luts {t['luts']} ffs {t['ffs']} brams {t['brams']} dsps {t['dsps']} "
              f"fmax {s.get('fmax_mhz')} MHz synth+pnr {s['wall_s']} s", flush=True)


def simulate(ns, screen: int, work: Path, synth: bool, pnr_n) -> None:
    """``run_one`` for each n of ``ns`` into n<N>.json; a simulation without synthesis
    keeps the committed synthesis of the same Verilog."""
    for n in ns:
        pnr = pnr_n is None or n in pnr_n
        res = run_one(n, screen, synth, work, pnr)
        if "synth" not in res:
            _keep_synthesis(res, _read(n))
            if "synth" in res:
                res["command"] = command(n, screen, True)
        _write(n, res)
        s = res.get("synth", {})
        t = s.get("total", {})
        print(f"n={n:3d} cycles {res['cycles']:7d} model {res['model_cycles']:9.0f} "
              f"diff {res['image_max_abs_diff']:g} sim {res['sim_wall_s']:.1f} s "
              f"({res['sim_clocks_per_s']} clk/s) luts {t.get('luts')} ffs {t.get('ffs')} "
              f"brams {t.get('brams')} dsps {t.get('dsps')} fmax {s.get('fmax_mhz')} MHz "
              f"synth {s.get('wall_s')} s", flush=True)


def refit(markdown: bool) -> None:
    """The resource fit (reports/rtl/fit.json, with the hold-out check from three
    synthesised n) from the committed results; with ``markdown`` docs/rtl.md's tables
    printed too."""
    committed = load_rtl_results(OUT)
    runs = committed["runs"]
    points = {r["n"]: r["synth"] for r in runs if "synth" in r}
    fit = None
    if len(points) >= 2:
        fit = fit_resources(points)
        fit["device"] = next(iter(points.values())).get("device")
        if len(points) >= 3:
            fit["holdout"] = holdout(points)
        write_json(OUT / "fit.json", fit)
        for unit, f in fit["units"].items():
            print(f"{unit:5s} ({f['law']}): " + "  ".join(
                f"{r} {f[r]['a']:.1f} + {f[r]['b']:.2f}x (err {f[r]['max_rel_error']:.1%})"
                for r in ("luts", "ffs", "brams", "dsps")))
    if markdown:
        print(markdown_tables(runs, fit, committed["variants"]))
        fmax = OUT / "fmax.json"
        if fmax.exists():
            print(fmax_table(json.loads(fmax.read_text())["rows"]))


def round_div_errors(bits: int, chunk: int = 1 << 24) -> int:
    """How many x in 0 ... (2^b - 1)^2 (every product of two b-bit words, the range a VCP
    node rounds) the node's ``(t + (t >> b)) >> b``, t = x + 2^(b-1), does NOT round to
    the nearest integer of x / (2^b - 1); checked exhaustively in chunks of ``chunk``
    with numpy, by the defining inequality 2 s r <= 2 x + s < 2 s (r + 1), s = 2^b - 1
    (no divisions; halves cannot occur, s being odd)."""
    import numpy as np
    s = (1 << bits) - 1
    top = s * s
    bad = 0
    for lo in range(0, top + 1, chunk):
        x = np.arange(lo, min(lo + chunk, top + 1), dtype=np.int64)
        t = x + (1 << (bits - 1))
        r = (t + (t >> bits)) >> bits
        y = 2 * x + s
        bad += int(np.count_nonzero((2 * s * r > y) | (y >= 2 * s * (r + 1))))
    return bad


def check_rounding(max_bits: int = 16) -> bool:
    """The rounding identity for b = 1 ... ``max_bits`` exhaustively (:func:`round_div_errors`),
    a line a width; True when it holds everywhere."""
    ok = True
    for b in range(1, max_bits + 1):
        t0 = time.perf_counter()
        bad = round_div_errors(b)
        ok &= bad == 0
        print(f"b = {b:2d}: {((1 << b) - 1) ** 2 + 1:>13,} products, {bad} wrong "
              f"({time.perf_counter() - t0:.1f} s)", flush=True)
    return ok


#: The Fmax study (``--fmax``): machines, VCP register stages a level and placer seeds.
FMAX_N = (8, 16)
FMAX_STAGES = (1, 2, 3)
FMAX_SEEDS = (1, 2, 3)


def fmax_sets(stages: int, retimed: bool = False) -> tuple:
    """The --set values of the Fmax study's design with ``stages`` VCP register stages a
    level: a level's latency one clock a stage (the PINNED clock), so that the stages
    divide it (``dse.rtl.clocks``); 1 stage is the bench's own design.  ``retimed``:
    built for its clock (``rtl.retimed=true``; docs/rtl.md, "Retimed")."""
    clock = next(float(kv.split("=")[1]) for kv in PINNED if kv.startswith("rtl.clock_ns="))
    return ((f"vcp.node_pipeline_stages={stages}", f"vcp.node_latency_ns={clock * stages:g}")
            + (("rtl.retimed=true",) if retimed else ()))


def fmax_key(r: dict) -> tuple:
    """A row's design in the Fmax study: (n, VCP stages a level, retimed)."""
    return r["n"], r["stages"], bool(r.get("retimed"))


def _median(xs: list):
    """The median of the numbers ``xs`` (None when there are none; the mean of the middle
    two rounded to 3 decimals)."""
    xs = sorted(xs)
    if not xs:
        return None
    k = len(xs) // 2
    return xs[k] if len(xs) % 2 else round((xs[k - 1] + xs[k]) / 2, 3)


def fmax_row(n: int, stages: int, seeds, screen: int, work: Path, done=None,
             retimed: bool = False) -> dict:
    """The committed design at ``n`` with ``stages`` VCP register stages a level,
    synthesised once (Yosys) and placed and routed once per placer seed of ``seeds``
    (nextpnr-ecp5): its row of reports/rtl/fmax.json (each seed's routed Fmax, their
    median, the resources, the wall times, the design hash).  ``done``: called with the
    row after each seed (to file partial results); ``retimed``: the design built for its
    clock (``fmax_sets``)."""
    from ..rtl.run import elaborate, synthesize_design
    from ..rtl.synth import place_and_route_fmax
    sets = fmax_sets(stages, retimed)
    cfg, _applied, _path, scene, vol = _inputs(n, screen, sets)
    p, _emu, _cam, vtext = elaborate(cfg, scene, vol, f"models/scenes/{SCENES[n]}")
    folder = work / "fmax" / f"n{n}-s{stages}{'-retimed' if retimed else ''}"
    t0 = time.perf_counter()
    s = synthesize_design(p, vtext, folder, place_and_route=False)
    row = {"n": n, "stages": stages, "retimed": retimed, "verilog_sha256": s["verilog_sha256"],
           "total": s["total"], "vcp": s["units"]["vcp"], "tool": s["tool"],
           "device": s["device"], "synth_wall_s": round(time.perf_counter() - t0, 1),
           "seeds": [], "fmax_mhz": [], "fmax_mhz_after_placement": [], "pnr_wall_s": [],
           "command": command(n, screen, True, sets)}
    for seed in seeds:
        t1 = time.perf_counter()
        r = place_and_route_fmax(folder, seed, f"nextpnr-seed{seed}.log")
        row["seeds"].append(seed)
        row["fmax_mhz"].append(r["fmax_mhz"])
        row["fmax_mhz_after_placement"].append(r["fmax_mhz_after_placement"])
        row["pnr_wall_s"].append(round(time.perf_counter() - t1, 1))
        row["pnr"] = r["pnr"].replace(f"--seed {seed}", "--seed SEED")
        row.setdefault("critical_path", {})[str(seed)] = r.get("critical_path")
        if r.get("pnr_error"):
            row["pnr_error"] = r["pnr_error"]
        row["median_mhz"] = _median([x for x in row["fmax_mhz"] if x is not None])
        print(f"n={n} stages={stages} retimed={retimed} seed={seed}: fmax {r['fmax_mhz']} MHz "
              f"({row['pnr_wall_s'][-1]} s; synthesis {row['synth_wall_s']} s)", flush=True)
        if done:
            done(row)
    return row


def merge_seeds(old: dict | None, row: dict) -> dict:
    """``row`` of fmax.json with the seeds of ``old`` (the row filed before, None if
    none) that it lacks, when ``old`` is of the same design; the seeds in order and the
    median again."""
    if not old or old.get("verilog_sha256") != row["verilog_sha256"]:
        return row
    keys = ("fmax_mhz", "fmax_mhz_after_placement", "pnr_wall_s")
    per = {s: tuple(old[k][i] for k in keys) for i, s in enumerate(old["seeds"])}
    per.update({s: tuple(row[k][i] for k in keys) for i, s in enumerate(row["seeds"])})
    out = dict(row, seeds=sorted(per))
    for j, k in enumerate(keys):
        out[k] = [per[s][j] for s in out["seeds"]]
    out["median_mhz"] = _median([x for x in out["fmax_mhz"] if x is not None])
    return out


def fmax_table(rows: list) -> str:
    """docs/rtl.md's Fmax table from reports/rtl/fmax.json's rows, as Markdown."""
    out = ["| n | VCP stages a level | retimed | Fmax routed, seeds (MHz) | median (MHz) "
           "| LUT4s | FFs | DSPs | VCP LUT4s | VCP FFs |",
           "|---:|---:|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(rows, key=lambda r: (fmax_key(r)[2],) + fmax_key(r)):
        seeds = ", ".join(f"{x:.2f} ({s})" if x is not None else f"– ({s})"
                          for s, x in zip(r["seeds"], r["fmax_mhz"]))
        med = "–" if r.get("median_mhz") is None else f"{r['median_mhz']:.2f}"
        t, v = r["total"], r["vcp"]
        out.append(f"| {r['n']} | {r['stages']} | {'yes' if r.get('retimed') else 'no'} "
                   f"| {seeds} | {med} | {t['luts']:,} "
                   f"| {t['ffs']:,} | {t['dsps']} | {v['luts']:,} | {v['ffs']:,} |")
    return "\n".join(out) + "\n"


def run_fmax(ns, stages, seeds, screen: int, work: Path, retimed: bool = False) -> None:
    """The Fmax study into reports/rtl/fmax.json, filed after every seed (rows of other
    (n, stages, retimed) already there are kept, and the file's other fields), then its
    table printed."""
    path = OUT / "fmax.json"

    def old_top() -> dict:
        return json.loads(path.read_text()) if path.exists() else {"rows": []}

    def filed(top: dict) -> dict:
        return {fmax_key(r): r for r in top["rows"]}

    def done(row):
        # Read again before each write: another --fmax run may have filed rows meanwhile
        # (of the same design: its seeds are kept beside these).
        top = old_top()
        rows = filed(top)
        rows[fmax_key(row)] = merge_seeds(rows.get(fmax_key(row)), row)
        write_json(path, {**top, "rows": sorted(rows.values(), key=fmax_key),
                          "note": "python -m dse.bench.rtl --fmax: per n and VCP stages a "
                                  "level, one Yosys synthesis and one nextpnr-ecp5 place and "
                                  "route a placer seed"})
    for n in ns:
        for st in stages:
            fmax_row(n, st, seeds, screen, work, done, retimed)
    print(fmax_table(list(filed(old_top()).values())))


ECP5_SCENE = "models/scenes/rtl-blobs.yaml"
ECP5_COMMAND = f"dse rtl models/akashi92-ecp5.yaml --scene {ECP5_SCENE} --out DIR --synth"


def _ecp5_design(sets=(), scene_path: str = ECP5_SCENE) -> tuple:
    """(cfg, defaults applied, scene, volume, Verilog) of models/akashi92-ecp5.yaml's own
    design with the --set values ``sets``, rendering ``scene_path`` (project-relative)."""
    from ..rtl.run import elaborate
    over = parse_overrides(list(sets))
    cfg, applied = twin_defaults(load_machine(ECP5_MODEL, over), {k for k, _ in over})
    path = ROOT / scene_path
    scene = load_scene(path)
    vol = read_scene_volume(scene, str(path), path.parent)
    *_, vtext = elaborate(cfg, scene, vol, scene_path)
    return cfg, applied, scene, vol, vtext


def _seed_entry(r: dict, wall_s=None) -> dict:
    """A placer seed's entry in ``synth.seeds`` from a place and route's result ``r``."""
    return {"fmax_mhz": r.get("fmax_mhz"),
            "fmax_mhz_after_placement": r.get("fmax_mhz_after_placement"),
            "critical_path": r.get("critical_path"), "pnr_wall_s": wall_s}


def run_ecp5(seeds, work: Path) -> int:
    """``--ecp5``: models/akashi92-ecp5.yaml's own design, ``dse rtl --synth`` of that
    file in work/ecp5 (its synthesis and seed-1 route reused when work/ecp5/rtl.json is
    of the same design), then nextpnr once more per other seed of ``seeds`` on the same
    netlist; reports/rtl/akashi92-ecp5.json gets the run with ``synth.seeds``: each
    seed's routed Fmax, after-placement estimate, critical path and wall time, their
    median, and whether the median meets ``rtl.clock_ns`` (``clock_met_median``).  Exit
    status 1 when a tool failed, 0 otherwise."""
    from ..rtl.run import clock_met
    from ..rtl.synth import place_and_route_fmax
    folder = work / "ecp5"
    cfg, applied, scene, vol, vtext = _ecp5_design()
    design = verilog_sha256(vtext)
    old = folder / "rtl.json"

    def ours() -> dict | None:
        """work/ecp5/rtl.json when it is of this design (None otherwise)."""
        r = json.loads(old.read_text()) if old.exists() else None
        return r if r and r.get("verilog_sha256") == design else None

    def filed() -> dict:
        """The seeds work/ecp5/rtl.json holds for this design (another --ecp5 run may
        have filed some meanwhile)."""
        return {x["seed"]: x for x in ((ours() or {}).get("synth") or {}).get("seeds", [])}
    prev = ours()
    if not (prev and prev.get("synth")):
        prev = run_twin(cfg, scene, vol, ECP5_SCENE, (ROOT / ECP5_SCENE).parent, folder,
                        synth=True, applied=applied,
                        progress=lambda m: print(f"  ecp5: {m}", file=sys.stderr, flush=True))
    if "synth_error" in prev:
        print(f"ecp5: {prev['synth_error']}", file=sys.stderr)
        write_json(OUT / "akashi92-ecp5.json", dict(prev, command=ECP5_COMMAND))
        return 1
    s = prev["synth"]
    per = {1: _seed_entry(s), **filed()}        # run_twin routes seed 1
    for seed in seeds:
        if seed in per and (seed != 1 or per[1]["fmax_mhz"] is not None):
            continue
        t0 = time.perf_counter()
        r = place_and_route_fmax(folder / "synth", seed, f"nextpnr-seed{seed}.log")
        per[seed] = _seed_entry(r, round(time.perf_counter() - t0, 1))
        print(f"ecp5 seed {seed}: fmax {r['fmax_mhz']} MHz", flush=True)
    per = {**filed(), **per}            # and those filed meanwhile
    s["seeds"] = [dict(per[q], seed=q) for q in sorted(per)]
    s["median_mhz"] = _median([x["fmax_mhz"] for x in s["seeds"] if x["fmax_mhz"]])
    s["clock_met_median"] = clock_met(s["median_mhz"], prev["clock_ns"])
    out = dict(prev, command=ECP5_COMMAND + " (then python -m dse.bench.rtl --ecp5: "
               "nextpnr per placer seed on the same netlist)")
    write_json(folder / "rtl.json", out)
    write_json(OUT / "akashi92-ecp5.json", out)
    print(f"ecp5: seeds {[x['fmax_mhz'] for x in s['seeds']]} MHz, median "
          f"{s['median_mhz']}; rtl.clock_ns {prev['clock_ns']:g} "
          f"{'met' if s['clock_met_median'] else 'NOT met'} by the median", flush=True)
    return 0


def committed_designs() -> list:
    """Every design of the committed results (:func:`load_rtl_results`): (label, n, extra
    --set values, its verilog_sha256) for each reports/rtl/n<N>.json with a hash, each
    row of variants.json and each row of fmax.json."""
    committed = load_rtl_results(OUT)
    extras = {(n, name): extra for n, name, extra in _variant_designs()}
    fmax = OUT / "fmax.json"
    rows = json.loads(fmax.read_text())["rows"] if fmax.exists() else []
    return ([(f"n{r['n']}", r["n"], (), r["verilog_sha256"])
             for r in committed["runs"] if r.get("verilog_sha256")]
            + [(f"n{v['n']} {v['name']}", v["n"], extras[v["n"], v["name"]],
                v["verilog_sha256"]) for v in committed["variants"]]
            + [(f"n{r['n']} fmax, VCP stages {r['stages']}"
                f"{', retimed' if r.get('retimed') else ''}", r["n"],
                fmax_sets(r["stages"], bool(r.get("retimed"))), r["verilog_sha256"])
               for r in rows])


def check_designs(screen: int = SCREEN) -> bool:
    """Elaborate every committed design again (no simulation, no synthesis) and compare
    its verilog_sha256 with the committed one, models/akashi92-ecp5.yaml's own design
    (reports/rtl/akashi92-ecp5.json) included; prints a line a design, returns whether
    all agree.  Minutes: the sixteen-plane designs take the longest."""
    from ..rtl.run import elaborate
    ok = True
    for label, n, extra, want in committed_designs():
        cfg, _applied, _path, scene, vol = _inputs(n, screen, extra)
        *_, vtext = elaborate(cfg, scene, vol, f"models/scenes/{SCENES[n]}")
        got = verilog_sha256(vtext)
        ok &= got == want
        print(f"{'same' if got == want else 'DIFFERENT'}  {label}: {got}", flush=True)
    # models/akashi92-ecp5.yaml's own design (dse rtl of that file, its scene), and the
    # same built plain for comparison.
    for name, sets in (("akashi92-ecp5.json", []), ("akashi92-ecp5-plain.json",
                                                     ["rtl.retimed=false"])):
        f = OUT / name
        if not f.exists():
            continue
        r = json.loads(f.read_text())
        got = verilog_sha256(_ecp5_design(sets, r["scene"])[-1])
        ok &= got == r["verilog_sha256"]
        print(f"{'same' if got == r['verilog_sha256'] else 'DIFFERENT'}  "
              f"models/akashi92-ecp5.yaml {' '.join(sets)}: {got}", flush=True)
    return ok


def main(argv=None) -> int:
    """``python -m dse.bench.rtl`` (the module docstring); exit status 0, 1 when --check
    finds a design changed.  Every mode but --check
    ends with the fit refreshed."""
    a = _parser().parse_args(argv)
    if a.check:
        return 0 if check_designs(a.screen) else 1
    if a.rounding:
        return 0 if check_rounding() else 1
    if a.fmax:
        run_fmax(a.fmax_n, a.fmax_stages, a.seeds, a.screen, Path(a.work), a.retimed)
        return 0
    if a.ecp5:
        return run_ecp5(a.seeds, Path(a.work))
    OUT.mkdir(parents=True, exist_ok=True)
    work = Path(a.work)
    if a.collect:
        collect(a.collect)
    elif a.restat:
        restat(a.restat)
    elif a.variants:
        run_variants(a.screen, work)
    elif a.synth_only:
        synth_only(a.n, a.screen, work, a.pnr_n, a.nodsp)
    elif not a.fit_only:
        simulate(a.n, a.screen, work, not a.no_synth, a.pnr_n)
    refit(a.markdown)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
