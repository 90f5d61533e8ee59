"""The twin against the model in the regimes that matter (docs/rtl.md, "Regimes"):
memory-bound at the paper's ratio, RDP-bound, VCP-bound, FIFO back-pressure and the tail
visible, each discrete and continuous, on ``models/akashi92-ecp5.yaml``.

:data:`REGIMES` names each regime, its ``--set`` overrides and the bottleneck it is built
to have; :func:`regime_entry` runs one through ``dse rtl``'s library call and gives the
entry of ``reports/rtl/regimes.json``.  ``python -m dse.rtl.regimes [--n 8 16]
[--screen 24]`` writes that file (minutes: one simulation per regime, n and model).
"""

from __future__ import annotations

__all__ = ["REGIMES", "SCENES", "MODEL", "regime_overrides", "regime_entry"]

#: The machine the regimes start from (its clock 50 ns, memory 2 clocks).
MODEL = "models/akashi92-ecp5.yaml"
#: The scene at each n: a volume that fills the machine.
SCENES = {8: "models/scenes/rtl-blobs.yaml", 16: "models/scenes/rtl-blobs16.yaml"}

#: (name, overrides, the bottleneck the regime is built to have).
REGIMES = (
    ("memory-bound, the paper's timing (memory 2 clocks of 50 ns, a ray 1)", (), "pvm"),
    ("memory-bound, the paper's 100 ns memory as 4 clocks of 25 ns, the RDP 1 a pixel",
     (("rtl.clock_ns", 25), ("rdp.pixel_test_ns", 25), ("rdp.ray_setup_ns", 25),
      ("rdp.span_setup_ns", 50), ("lut.latency_ns", 25), ("vcp.node_latency_ns", 25),
      ("sp.pixel_ns", 25)), "pvm"),
    ("RDP-bound (every pixel tested, 1 clock each)", (("rdp.cull_mode", "pixels"),), "rdp"),
    ("VCP-bound (a node 6 clocks in 2 stages: 3 a ray; memory 1 clock)",
     (("memory.cycle_ns", 50), ("memory.access_ns", 50), ("vcp.node_latency_ns", 300),
      ("vcp.node_pipeline_stages", 2)), "vcp"),
    ("FIFO back-pressure (one-ray FIFOs, the SP 4 clocks a pixel)",
     (("fifo.rdp_pvm", 1), ("fifo.pvm_lut", 1), ("fifo.lut_vcp", 1), ("fifo.vcp_sp", 1),
      ("sp.pixel_ns", 200)), "sp"),
    ("tail visible (culling off, n/4 nodes, 2-stage VCP nodes of 2 clocks)",
     (("rdp.culling", False), ("vmu.nodes", "n/4"), ("vcp.node_pipeline_stages", 2),
      ("vcp.node_latency_ns", 100)), "pvm"),
)


def regime_overrides(over, n: int, screen: int, interpolation: str) -> list:
    """The (key, value) overrides of a regime at ``n`` on a ``screen`` x ``screen``
    screen with ``interpolation`` (continuous on split banks, so a plane is one read)."""
    out = [("volume.n", n), ("screen.width", screen), ("screen.height", screen),
           ("vmu.interpolation", interpolation)]
    if interpolation == "continuous":
        out.append(("vmu.split_banks", True))
    out += [(k, n // 4 if v == "n/4" else v) for k, v in over]
    return out


def regime_entry(name: str, over, n: int, screen: int, interpolation: str, root) -> dict:
    """Run regime ``name`` (its ``over``) at ``n`` through :func:`dse.rtl.run.compare_twin`
    (``root``: the project folder) and return its entry:
    name, n, interpolation, overrides, cycles, model_cycles, units_equal,
    image_max_abs_diff, bottleneck_model, bottleneck_rtl."""
    from pathlib import Path

    from ..config import load_machine, load_scene
    from ..io.volume import read_scene_volume
    from .run import compare_twin, twin_defaults
    sets = regime_overrides(over, n, screen, interpolation)
    cfg = load_machine(Path(root) / MODEL, sets)
    cfg, _applied = twin_defaults(cfg, {k for k, _ in sets})
    scene_path = Path(root) / SCENES[n]
    scene = load_scene(scene_path)
    volume = read_scene_volume(scene, str(scene_path), scene_path.parent)
    r, _frame, _rgb = compare_twin(cfg, scene, volume, SCENES[n], scene_path.parent)
    return {"name": name, "n": n, "interpolation": interpolation,
            "overrides": {k: v for k, v in sets}, "cycles": r["cycles"],
            "model_cycles": r["model_cycles"],
            "units_equal": r["units_equal"] and r["fifos_equal"],
            "image_max_abs_diff": r["image_max_abs_diff"],
            "bottleneck_model": r["bottleneck_model"], "bottleneck_rtl": r["bottleneck_rtl"]}


def main(argv=None) -> int:
    """Write reports/rtl/regimes.json: every regime at each ``--n``, discrete and
    continuous, on ``--screen`` x ``--screen`` screens."""
    import argparse
    from pathlib import Path

    from .run import write_json
    ap = argparse.ArgumentParser(prog="python -m dse.rtl.regimes")
    ap.add_argument("--n", type=int, nargs="+", default=[8, 16])
    ap.add_argument("--screen", type=int, default=24)
    ap.add_argument("--out", default="reports/rtl/regimes.json")
    a = ap.parse_args(argv)
    root = Path(__file__).resolve().parents[2]
    entries = []
    for n in a.n:
        for interp in ("discrete", "continuous"):
            for name, over, _want in REGIMES:
                e = regime_entry(name, over, n, a.screen, interp, root)
                print(f"n={n} {interp} {name}: {e['cycles']} / {e['model_cycles']} "
                      f"{e['bottleneck_model']}/{e['bottleneck_rtl']}", flush=True)
                entries.append(e)
    write_json(Path(a.out), {
        "model": MODEL, "scenes": {str(k): v for k, v in SCENES.items() if k in a.n},
        "screen": [a.screen, a.screen],
        "command": f"python -m dse.rtl.regimes --n {' '.join(map(str, a.n))} "
                   f"--screen {a.screen}",
        "regimes": entries})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
