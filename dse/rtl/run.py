"""``dse rtl`` as a library call: elaborate, write Verilog, simulate one frame, compare
with the emulator and the event model, optionally synthesise; write the results."""

from __future__ import annotations

import hashlib
import json
import re
import time
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_write

__all__ = ["twin_defaults", "run_twin", "compare_twin", "RTL_DEFAULTS", "elaborate",
           "verilog_sha256", "write_json", "bottleneck_from_counters", "clock_met"]

#: Fixed-point settings the twin needs, used where the model leaves them unset.
RTL_DEFAULTS = (("rdp.setup_bits", 16), ("lut.output_bits", 8), ("vcp.datapath_bits", 8),
                ("lut.delta_d_levels", 4))


def twin_defaults(cfg, user_keys) -> tuple:
    """(``cfg`` with the twin's fixed-point defaults, :data:`RTL_DEFAULTS`, where the
    model leaves them unset and the user did not set them (``user_keys``: the dotted keys
    given with --set), the (key, value) pairs applied).  ``cfg`` itself when none apply."""
    from ..config.load import machine_from_dict
    unset = {"rdp.setup_bits": cfg.rdp.setup_bits is None,
             "lut.output_bits": cfg.lut.output_bits is None,
             "vcp.datapath_bits": cfg.vcp.datapath_bits is None,
             "lut.delta_d_levels": cfg.lut.delta_d_levels == "exact"}
    applied = [(k, v) for k, v in RTL_DEFAULTS if unset[k] and k not in user_keys]
    if not applied:
        return cfg, ()
    return machine_from_dict(cfg.model_dump(mode="json"), "(dse rtl defaults)", applied), \
        tuple(applied)


def write_json(path: Path, obj) -> None:
    """``obj`` as indented JSON with sorted keys at ``path``, written whole or not at all
    (:func:`dse.io.atomic.atomic_write`: the folder is created)."""
    atomic_write(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")


def verilog_sha256(text: str) -> str:
    """The design's identity (ties a synthesis to a simulation): SHA-256 of its Verilog
    without the source-location attributes, which move when a line of dse/rtl moves."""
    return hashlib.sha256(re.sub(r'\(\* src = "[^"]*" \*\)', "", text).encode()).hexdigest()


def elaborate(cfg, scene, volume, source: str):
    """(params, emulator, camera, Verilog text) of the twin for machine ``cfg`` rendering
    ``scene`` with ``volume``'s voxels (``source``: the scene's name in messages).  Raises
    InputError for what the twin does not build."""
    from .sim import verilog
    p, emu, cam = _view(cfg, scene, volume, source)
    return p, emu, cam, verilog(p)


def synthesize_design(p, vtext: str, folder: Path, place_and_route: bool = True,
                      nodsp: bool = False) -> dict:
    """Synthesis (and place and route) of the twin ``p`` whose simulated Verilog is
    ``vtext``: the machine behind its host bus (``dse.rtl.shell``, the pins a board would
    give it), top module ``machine_top``.  The result of ``dse.rtl.synth.synthesize``
    with ``verilog_sha256`` (of ``vtext``, the design simulated; also written to
    ``folder``/verilog_sha256) and ``top``."""
    from .sim import SHELL_TOP, shell_verilog
    from .synth import synthesize
    s = synthesize(shell_verilog(p), folder, place_and_route=place_and_route, top=SHELL_TOP,
                   nodsp=nodsp)
    s["verilog_sha256"] = verilog_sha256(vtext)
    (Path(folder) / "verilog_sha256").write_text(s["verilog_sha256"] + "\n")
    s["top"] = f"{SHELL_TOP}: the machine behind a 16-bit host bus (dse/rtl/shell.py)"
    return s


def clock_met(fmax_mhz, clock_ns: float):
    """Whether a routed Fmax (MHz) meets the twin's clock ``rtl.clock_ns`` (None when
    there is no routed Fmax): 1000 / clock_ns MHz or more."""
    if fmax_mhz is None:
        return None
    return bool(fmax_mhz * clock_ns >= 1000.0)


def bottleneck_from_counters(units: dict) -> str:
    """The bottleneck the counters show: the unit furthest down the pipeline with no
    starved clock between its first take and its latest (``starved_active`` 0; the
    RDP, a source, has none), which nothing upstream kept waiting."""
    from .top import UNITS
    best = "rdp"
    for name in UNITS:
        if units.get(name, {}).get("starved_active") == 0 and units[name]["rays_in"]:
            best = name
    return best


def _differences(cycles, mf, frame, diff) -> list[str]:
    """What differs between the twin's frame and the model's: the cycles, the counters
    one for one, the FIFOs' largest occupancies, the image."""
    from .model import compare_counters
    out = []
    if cycles != mf.cycles:
        out.append(f"cycles rtl {cycles} model {mf.cycles}")
    out += compare_counters(frame.units, mf.units)
    out += [f"fifo {d}" for d in compare_counters(frame.fifos, mf.fifos)]
    if diff != 0:
        out.append(f"image max abs diff {diff:g}")
    return out


def compare_twin(cfg, scene, volume, source: str, base_dir, p=None, emu=None, cam=None,
                 frame=None):
    """(the comparison fields of rtl.json, the frame, the twin's RGB image) of one
    simulated frame of the twin for ``cfg``, ``scene`` and ``volume`` (``source``,
    ``base_dir``: the scene's name and folder; ``p``, ``emu``, ``cam``: the elaborated
    twin, built here when None; ``frame``: its simulated frame, simulated here when None)
    against the event model of the same config and scene in the twin's clock (nothing
    from the simulation goes into it) and the emulator."""
    from .model import model_frame
    from .rdp import pipeline_depth
    from .sim import simulate_frame
    from .top import UNITS
    if p is None:
        p, emu, cam = _view(cfg, scene, volume, source)
    if frame is None:
        frame = simulate_frame(p)
    image = emu.render(cam)
    rgb = frame.image_words / float(p.scale)
    diff = float(np.max(np.abs(rgb - image.rgb))) if rgb.size else 0.0
    mf = model_frame(cfg, scene, source, base_dir)
    c = p.clocks
    differences = _differences(frame.cycles, mf, frame, diff)
    out = {
        "cycles": frame.cycles, "model_cycles": mf.cycles,
        "cycles_match": mf.cycles == frame.cycles,
        "units": frame.units, "model_units": mf.units, "fifos": frame.fifos,
        "model_fifos": mf.fifos,
        "units_equal": not any(d.startswith(UNITS) for d in differences),
        "fifos_equal": not any(d.startswith("fifo") for d in differences),
        "differences": differences, "equal": not differences,
        "bottleneck_model": mf.bottleneck,
        "bottleneck_rtl": bottleneck_from_counters(frame.units),
        "clock_ns": cfg.rtl.clock_ns,
        "unit_clocks": {"memory.cycle_ns": c.memory_cycle, "rdp.pixel_test_ns": c.pixel_test,
                        "rdp.ray_setup_ns": c.ray_setup, "rdp.span_setup_ns": c.span_setup,
                        "lut.latency_ns": c.lut_latency, "lut.pass": c.lut_pass,
                        "vcp.node_latency_ns": c.vcp_node_latency,
                        "vcp.node_interval": c.vcp_node_interval, "sp.pixel_ns": c.sp_pixel},
        "rdp_pipeline_stages": pipeline_depth(p), "fill_clocks": frame.fill_clocks,
        "image_max_abs_diff": diff, "rays_dispatched": frame.rays,
        "model_rays_dispatched": mf.result.rays_dispatched,
        "emulator_rays": image.rays_dispatched,
        "pixels": p.width * p.height, "n": p.n, "nodes": p.nodes, "passes": p.passes,
        "vcp_levels": p.levels, "screen": [p.width, p.height], "volume_dims": list(p.dims),
        "scene": source, "fixed_point": {"rdp.setup_bits": p.frac_bits,
                                         "lut.output_bits": cfg.lut.output_bits,
                                         "vcp.datapath_bits": p.bits,
                                         "lut.delta_d_levels": p.delta_levels},
        "fifo_depths": list(p.fifo_depths), "vcp_stages_per_level": p.vcp_stages,
        "sim_wall_s": round(frame.wall_s, 3),
        "sim_clocks_per_s": round(frame.sim_cycles / frame.wall_s, 1) if frame.wall_s else None,
    }
    return out, frame, rgb


def _view(cfg, scene, volume, source: str):
    """(params, emulator, camera) of the twin for one view."""
    from ..geometry.camera import camera_from_config
    from ..render.emulator import MachineEmulator
    from .params import rtl_params
    emu = MachineEmulator(cfg, scene, volume, source)
    cam = camera_from_config(scene.camera)
    return rtl_params(cfg, scene, emu, cam), emu, cam


def run_twin(cfg, scene, volume, source: str, base_dir, out_dir: Path, synth: bool = False,
             applied=(), progress=None, place_and_route: bool = True, more_views=()) -> dict:
    """Everything ``dse rtl`` does: elaborate the twin for ``cfg`` (the design depends on
    the config only), write out_dir/machine.v, simulate the frame of ``scene`` and
    ``volume`` (read from ``base_dir``, named ``source``) and those of ``more_views``
    ((scene, volume, source, base_dir) each) back to back on that one design
    (frame.exr, frame.png; frame-<k>.exr, .png for the k-th further view), compare each
    with the model and the emulator (:func:`compare_twin`), and with ``synth`` synthesise
    (and with ``place_and_route`` place and route) it.  ``applied``: the defaults
    :func:`twin_defaults` applied; ``progress``: called with a message per step.  Returns
    the rtl.json object (also written to out_dir/rtl.json, before the synthesis too):
    the first frame's fields, ``frames`` (one entry per view), and ``differences`` (what
    differs in any frame; empty when the twin and the model agree)."""
    from ..io.images import write_exr, write_png
    from .sim import simulate_frames, verilog
    say = progress or (lambda msg: None)
    say("elaborating and writing machine.v")
    views = [(scene, volume, source, base_dir), *more_views]
    built = [_view(cfg, sc, vol, src) for sc, vol, src, _b in views]
    vtext = verilog(built[0][0])
    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write(out_dir / "machine.v", vtext)
    p0 = built[0][0]
    say(f"simulating {len(views)} frame(s) ({p0.width}x{p0.height}, n = {p0.n}, "
        f"{p0.nodes} nodes) and running the event model of the same config (dse simulate)")
    frames = simulate_frames(p0, [b[0] for b in built])
    entries = []
    for k, ((sc, vol, src, base), (p, emu, cam), fr) in enumerate(zip(views, built, frames)):
        e, _fr, rgb = compare_twin(cfg, sc, vol, src, base, p, emu, cam, frame=fr)
        stem = "frame" if k == 0 else f"frame-{k}"
        write_exr(out_dir / f"{stem}.exr", rgb)
        write_png(out_dir / f"{stem}.png", rgb)
        entries.append(e)
    out = dict(entries[0])
    if len(entries) > 1:
        keep = ("scene", "cycles", "model_cycles", "cycles_match", "units", "model_units",
                "fifos", "model_fifos", "units_equal", "fifos_equal", "differences",
                "equal", "bottleneck_model", "bottleneck_rtl", "image_max_abs_diff",
                "rays_dispatched", "model_rays_dispatched", "emulator_rays", "fill_clocks",
                "volume_dims")
        out["frames"] = [{k: e[k] for k in keep} for e in entries]
        out["differences"] = [f"frame {k}: {d}" for k, e in enumerate(entries)
                              for d in e["differences"]]
        out["equal"] = not out["differences"]
    files = ["machine.v"] + [f"{'frame' if k == 0 else f'frame-{k}'}.{x}"
                             for k in range(len(entries)) for x in ("exr", "png")]
    out.update({"defaults_applied": {k: v for k, v in applied},
                "files": files + ["rtl.json"], "verilog_sha256": verilog_sha256(vtext)})
    if synth:
        write_json(out_dir / "rtl.json", out)     # the simulation's results first
        say("synthesising (yosys synth_ecp5) and placing and routing (nextpnr-ecp5)")
        t0 = time.perf_counter()
        try:
            s = synthesize_design(p0, vtext, out_dir / "synth",
                                  place_and_route=place_and_route)
        except RuntimeError as exc:     # a tool failed: the simulation's results stand
            out["synth_error"] = str(exc)
        else:
            s["wall_s"] = round(time.perf_counter() - t0, 1)
            s["clock_met"] = clock_met(s.get("fmax_mhz"), out["clock_ns"])
            out["synth"] = s
    write_json(out_dir / "rtl.json", out)
    return out
