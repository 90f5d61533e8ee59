"""The register-transfer twin at n = 4, 8, 16 and 32: simulation (cycles against the
model, image against the emulator), full synthesis and place-and-route, and the resource
fit.  Writes reports/rtl/n<N>.json (each ``dse rtl --synth`` result) and
reports/rtl/fit.json; prints a table.  Slow (synthesis at n = 32 takes many minutes).

    python -m dse.bench.rtl                 # n = 4 8 16 32
    python -m dse.bench.rtl --n 16 32       # some of them
    python -m dse.bench.rtl --fit-only      # refit from the committed n<N>.json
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
from ..rtl.fit import fit_resources
from ..rtl.run import run_twin, twin_defaults

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "reports" / "rtl"
MODEL = ROOT / "models" / "akashi92.yaml"
#: Scene per n: a volume that fills the machine where one is shipped (the sphere at 32).
SCENES = {4: "rtl-parallel.yaml", 8: "rtl-blobs.yaml", 16: "rtl-blobs.yaml",
          32: "rtl-sphere.yaml"}
SCREEN = 32
#: The RDP the committed results are of: a test per pixel, in scanline order (the RDP of
#: models/akashi92-ecp5.yaml; models/akashi92.yaml's default culls by spans).
PINNED = ("rdp.cull_mode=pixels", "rdp.order=scanline")


def _inputs(n: int, screen: int):
    over = parse_overrides([f"volume.n={n}", f"screen.width={screen}",
                            f"screen.height={screen}", *PINNED])
    cfg, applied = twin_defaults(load_machine(MODEL, over), {k for k, _ in over})
    path = SCENES_DIR / SCENES[n]
    scene = load_scene(path)
    vol = read_scene_volume(scene, str(path), path.parent)
    return cfg, applied, path, scene, vol


def synth_one(n: int, screen: int, work: Path, pnr: bool = True) -> dict:
    """Synthesis (and place and route) of the design ``run_one`` simulates, without the
    simulation: the ``synth`` part of its rtl.json, with the Verilog's SHA-256."""
    from ..rtl.run import elaborate, verilog_sha256
    from ..rtl.synth import synthesize
    cfg, _applied, path, scene, vol = _inputs(n, screen)
    t0 = time.perf_counter()
    _p, _emu, _cam, vtext = elaborate(cfg, scene, vol, f"models/scenes/{SCENES[n]}")
    print(f"  n={n}: elaborated in {time.perf_counter() - t0:.0f} s; synthesising",
          file=sys.stderr, flush=True)
    t1 = time.perf_counter()
    s = synthesize(vtext, work / f"n{n}" / "synth", place_and_route=pnr)
    s["wall_s"] = round(time.perf_counter() - t1, 1)
    s["verilog_sha256"] = verilog_sha256(vtext)
    return s


def run_one(n: int, screen: int, synth: bool, work: Path, pnr: bool = True) -> dict:
    cfg, applied, path, scene, vol = _inputs(n, screen)
    t0 = time.perf_counter()
    res = run_twin(cfg, scene, vol, f"models/scenes/{SCENES[n]}", path.parent, work / f"n{n}",
                   synth=synth, applied=applied, place_and_route=pnr,
                   progress=lambda m: print(f"  n={n}: {m}", file=sys.stderr, flush=True))
    res["wall_s"] = round(time.perf_counter() - t0, 1)
    res["command"] = command(n, screen, synth)
    return res


def command(n: int, screen: int, synth: bool) -> str:
    """The ``dse rtl`` command that gives the same result."""
    return (f"dse rtl models/akashi92.yaml --scene models/scenes/{SCENES[n]} "
            f"--set volume.n={n} --set screen.width={screen} "
            f"--set screen.height={screen} "
            + "".join(f"--set {kv} " for kv in PINNED)
            + f"--out DIR{' --synth' if synth else ''}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[4, 8, 16, 32])
    ap.add_argument("--screen", type=int, default=SCREEN)
    ap.add_argument("--no-synth", action="store_true")
    ap.add_argument("--pnr-n", type=int, nargs="*", default=None,
                    help="place and route (Fmax) only these n (default: all)")
    ap.add_argument("--fit-only", action="store_true")
    ap.add_argument("--collect", metavar="WORK", nargs="+",
                    help="copy WORK/n<N>/rtl.json (and its Yosys statistics) into reports/rtl/")
    ap.add_argument("--restat", metavar="WORK", nargs="+",
                    help="re-read the Yosys statistics kept in WORK/n<N>/synth/stat.json "
                         "(and the design hash of its machine.v) into reports/rtl/n<N>.json "
                         "(after a change of the parser)")
    ap.add_argument("--synth-only", action="store_true",
                    help="synthesise (and place and route) without simulating; the result "
                         "goes into reports/rtl/n<N>.json's synth, beside its simulation")
    ap.add_argument("--work", default="/tmp/dse-bench-rtl")
    a = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    if a.collect:
        # Runs whose synthesis was still going: their simulation's rtl.json (and the Yosys
        # statistics when they are there) into reports/rtl/.
        from ..rtl.synth import parse_stat
        for work in a.collect:
            for f in sorted(Path(work).glob("n*/rtl.json")):
                n = int(f.parent.name[1:])
                r = json.loads(f.read_text())
                stat = f.parent / "synth" / "stat.json"
                if "synth" not in r and stat.exists():
                    r["synth"] = parse_stat(json.loads(stat.read_text()))
                    r["synth"]["note"] = "resources only: place and route not run"
                old = (json.loads((OUT / f"n{n}.json").read_text()).get("synth")
                       if (OUT / f"n{n}.json").exists() else None)
                if ("synth" not in r and old
                        and old.get("verilog_sha256") == r.get("verilog_sha256")):
                    r["synth"] = old        # the committed synthesis of the same design
                r["command"] = command(n, r["screen"][0], "synth" in r)
                (OUT / f"n{n}.json").write_text(json.dumps(r, indent=2, sort_keys=True) + "\n")
                print(f"n={n}: collected {f}")
    elif a.restat:
        from ..rtl.synth import parse_stat
        for work in a.restat:
            for stat in sorted(Path(work).glob("n*/synth/stat.json")):
                n = int(stat.parent.parent.name[1:])
                f = OUT / f"n{n}.json"
                if f.exists():
                    r = json.loads(f.read_text())
                    r["synth"].update(parse_stat(json.loads(stat.read_text())))
                    v = stat.parent / "machine.v"
                    if v.exists():
                        from ..rtl.run import verilog_sha256
                        r["synth"]["verilog_sha256"] = verilog_sha256(v.read_text())
                    f.write_text(json.dumps(r, indent=2, sort_keys=True) + "\n")
                    print(f"n={n}: re-read {stat}")
    elif a.synth_only:
        for n in a.n:
            pnr = a.pnr_n is None or n in a.pnr_n
            s = synth_one(n, a.screen, Path(a.work), pnr)
            f = OUT / f"n{n}.json"
            r = json.loads(f.read_text()) if f.exists() else {"n": n}
            if r.get("verilog_sha256") not in (None, s["verilog_sha256"]):
                s["note"] = ("synthesised from another Verilog than the simulation's "
                             "(the design changed since): run without --synth-only")
            r["synth"] = s
            r["command"] = command(n, a.screen, True)
            f.write_text(json.dumps(r, indent=2, sort_keys=True) + "\n")
            t = s["total"]
            print(f"n={n:3d} luts {t['luts']} ffs {t['ffs']} brams {t['brams']} dsps {t['dsps']} "
                  f"fmax {s.get('fmax_mhz')} MHz synth+pnr {s['wall_s']} s", flush=True)
    elif not a.fit_only:
        for n in a.n:
            pnr = a.pnr_n is None or n in a.pnr_n
            res = run_one(n, a.screen, not a.no_synth, Path(a.work), pnr)
            f = OUT / f"n{n}.json"
            if "synth" not in res and f.exists():
                # A simulation alone keeps the committed synthesis of the same Verilog.
                old = json.loads(f.read_text()).get("synth")
                if old and old.get("verilog_sha256") == res["verilog_sha256"]:
                    res["synth"] = old
                    res["command"] = command(n, a.screen, True)
            (OUT / f"n{n}.json").write_text(json.dumps(res, indent=2, sort_keys=True) + "\n")
            s = res.get("synth", {})
            t = s.get("total", {})
            print(f"n={n:3d} cycles {res['cycles']:7d} model {res['model_cycles']:9.0f} "
                  f"diff {res['image_max_abs_diff']:g} sim {res['sim_wall_s']:.1f} s "
                  f"({res['sim_clocks_per_s']} clk/s) luts {t.get('luts')} ffs {t.get('ffs')} "
                  f"brams {t.get('brams')} dsps {t.get('dsps')} fmax {s.get('fmax_mhz')} MHz "
                  f"synth {s.get('wall_s')} s", flush=True)
    points = {}
    for f in sorted(OUT.glob("n*.json")):
        r = json.loads(f.read_text())
        if "synth" in r:
            points[r["n"]] = r["synth"]
    if len(points) >= 2:
        fit = fit_resources(points)
        (OUT / "fit.json").write_text(json.dumps(fit, indent=2, sort_keys=True) + "\n")
        for unit, f in fit["units"].items():
            print(f"{unit:5s} ({f['law']}): " + "  ".join(
                f"{r} {f[r]['a']:.1f} + {f[r]['b']:.2f}x (err {f[r]['max_rel_error']:.1%})"
                for r in ("luts", "ffs", "brams", "dsps")))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
