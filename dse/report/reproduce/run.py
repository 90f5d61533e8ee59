"""The paper's reproduction computed, step by step, and written (``dse reproduce``).

:func:`compute_reproduction` runs the steps (library calls only) and returns
one dict; :func:`run_reproduce` also writes ``reproduce.md``, ``index.html``
(self-contained), ``figures/`` and ``results.json`` (:func:`results_payload`)
under the output folder, each file atomically.  The same model gives
byte-identical files: no wall time or date is written.  The grid is this
module's ``SIZES_N``, ``CYCLES_NS`` and ``FINE_CYCLES_NS`` (from :mod:`.paper`),
read when the steps run.

Which tier computes what (all exact where used; docs/tiers.md):

* the headline (full screen) and the standard view with culling: the event
  model, cross-checked by the closed form;
* the n x memory-cycle table: the vector tier (exact for every
  configuration), cross-checked by the closed form everywhere and by the
  event model at the table's four corners;
* the fine grid behind the figures, and the scenes and interpolation
  variants: the closed form where ``analytic_exact`` says it is exact, else
  the vector tier;
* the culling modes and the assumptions (:mod:`.assumptions`): the vector tier."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from ... import __version__
from ...api import simulate
from ...config.load import load_machine, load_scene
from ...config.machine import MachineConfig
from ...errors import InputError
from ...geometry.view import resolve_geometry
from ...io.shipped import models_dir
from ...machine.dispatch import ray_stream
from ...machine.timing import machine_timing, vcp_depth
from ...sweep.identity import canonical_json, sha256_hex
from ...sweep.metrics import flatten_metrics
from ...tiers.analytic import analytic_exact
from ...tiers.dispatch import run_tier
from .assumptions import compute_assumptions
from .cost import compute_cost
from .paper import CYCLES_NS, FINE_CYCLES_NS, SIZES_N

__all__ = ["compute_reproduction", "run_reproduce", "results_payload", "STEPS"]

#: The committed scenes (their files with a size known without reading a volume).
SCENES_DIR = models_dir() / "scenes"


def _both(cfg: MachineConfig) -> dict:
    """``{"event", "analytic", "rel_diff"}``: ``cfg`` on the standard view with the event
    model and with the closed form (result JSON each), and their frames' relative
    difference."""
    ev = simulate(cfg, fidelity="event")
    an = simulate(cfg, fidelity="analytic")
    e, a = ev.to_json(), an.to_json()
    rel = abs(e["frame_time_s"] - a["frame_time_s"]) / e["frame_time_s"] if e["frame_time_s"] else 0
    return {"event": e, "analytic": a, "rel_diff": rel}


def _exact_tier(timing, stream) -> tuple[str, dict]:
    """``(tier, result JSON)``: the closed form where it is exact for ``stream``, else the vector
    tier."""
    exact, _why = analytic_exact(timing, stream.pixels, stream.dispatched)
    tier = "analytic" if exact else "vector"
    return tier, run_tier(tier, timing, stream).to_json()


def _variant_maker(base: MachineConfig):
    """``(data, variant)``: ``base`` as a JSON dict, and ``variant(**{"section__key":
    value})``, which builds a validated config from ``base`` with those keys changed
    (a new ``volume__n`` resets ``vmu.nodes`` to follow it)."""
    data = base.model_dump(mode="json")

    def variant(**over) -> MachineConfig:
        """``base`` with the ``section__key=value`` overrides, validated."""
        d = json.loads(json.dumps(data))
        for key, val in over.items():
            sec, name = key.split("__")
            d.setdefault(sec, {})[name] = val
        if "volume__n" in over:
            d["vmu"]["nodes"] = None
        return MachineConfig.model_validate_json(json.dumps(d))
    return data, variant


def _grid(variant, say) -> tuple[list, list, list, list]:
    """``(table, checks, fine, rows)``: the n x memory-cycle table (vector tier and closed
    form per cell), the event model's frames at the table's corners, the fine grid
    (every :data:`FINE_CYCLES_NS` cycle per n, exact tier) and the fine grid's points as
    sweep-store rows (so the sweep report's maps and sensitivity read them)."""
    table, checks, fine, rows = [], [], [], []
    corners = {(n, c) for n in (SIZES_N[0], SIZES_N[-1]) for c in (CYCLES_NS[0], CYCLES_NS[-1])}
    for n in SIZES_N:
        cfg_n = variant(volume__n=n, rdp__culling=True)
        stream = ray_stream(cfg_n, resolve_geometry(cfg_n, None))
        for c in CYCLES_NS:
            say(f"n = {n}, memory cycle = {c} ns: vector tier and closed form ...")
            timing = machine_timing(variant(volume__n=n, memory__cycle_ns=c, rdp__culling=True))
            v = run_tier("vector", timing, stream).to_json()
            a = run_tier("analytic", timing, stream).to_json()
            rel = abs(v["frame_time_s"] - a["frame_time_s"]) / v["frame_time_s"]
            table.append({"n": n, "cycle_ns": c, "vector": v, "analytic": a, "rel_diff": rel})
            if (n, c) in corners:
                say(f"n = {n}, memory cycle = {c} ns: event model (cross-check) ...")
                e = run_tier("event", timing, stream).to_json()
                checks.append({"n": n, "cycle_ns": c, "event_frame_time_s": e["frame_time_s"],
                               "vector_frame_time_s": v["frame_time_s"],
                               "equal": e["frame_time_s"] == v["frame_time_s"]})
        say(f"n = {n}: fine grid of {len(FINE_CYCLES_NS)} memory cycles ...")
        for c in FINE_CYCLES_NS:
            cfg = variant(volume__n=n, memory__cycle_ns=c, rdp__culling=True)
            tier, j = _exact_tier(machine_timing(cfg), stream)
            fine.append({"n": n, "cycle_ns": c, "frame_time_s": j["frame_time_s"],
                         "bottleneck": j["bottleneck"], "tier": tier})
            rows.append(_store_row(len(rows), cfg, j, {"volume.n": n, "memory.cycle_ns": c}))
    return table, checks, fine, rows


def _store_row(index: int, cfg: MachineConfig, result: dict, values: dict) -> dict:
    """A point in the sweep store's row format: ``index``, the config and its hash, the result's
    flat metrics and the axis ``values``."""
    config_json = canonical_json(cfg.model_dump(mode="json"))
    metrics = flatten_metrics(dict(result))
    row = {"point_index": index, "config_hash": sha256_hex(config_json), "status": "done",
           "frame_time_s": metrics.pop("frame_time_s"), "scene": "standard", "scene_index": 0,
           "fidelity": metrics.get("tier", "analytic"), "outputs": "timing", "seed": 0,
           "error": None, "wall_s": None, "tool_version": __version__,
           "config_json": config_json}
    row.update(values)
    row.update(metrics)
    return row


def _scenes(variant, say) -> tuple[list, list]:
    """``(rows, skipped)``: culling on and off on every committed scene whose size needs no
    volume file (exact tier), and the scenes left out with why."""
    cfg_on, cfg_off = variant(rdp__culling=True), variant(rdp__culling=False)
    timing = machine_timing(cfg_on)
    out, skipped = [], []
    files = sorted(SCENES_DIR.glob("*.yaml")) if SCENES_DIR.is_dir() else []
    for f in files:
        rel = f"models/scenes/{f.name}"
        try:
            scene = load_scene(f)
        except InputError as exc:
            skipped.append({"file": rel, "why": str(exc)})
            continue
        if scene.volume.path is not None:
            skipped.append({"file": rel, "why": "its size is in a volume file"})
            continue
        say(f"scene {scene.name}: culling on and off ...")
        geom = resolve_geometry(cfg_on, scene, str(f), f.parent)
        on_stream = ray_stream(cfg_on, geom)
        off_stream = ray_stream(cfg_off, geom)
        tier, on = _exact_tier(timing, on_stream)
        _, off = _exact_tier(machine_timing(cfg_off), off_stream)
        out.append({"scene": scene.name, "file": rel, "dims": list(geom.dims),
                    "rays_total": on["rays_total"], "rays_dispatched": on["rays_dispatched"],
                    "culled_fraction": on["rays_culled"] / on["rays_total"],
                    "frame_on_s": on["frame_time_s"], "frame_off_s": off["frame_time_s"],
                    "bottleneck_on": on["bottleneck"], "tier": tier})
    return out, skipped


def _interpolation(variant, say) -> list:
    """The standard view (culling on) with discrete, continuous (with and without split banks) and
    the paper's printed weights: PVM cycles per ray, frame time, bottleneck, tier."""
    cases = (("discrete", "discrete", False), ("continuous", "continuous", False),
             ("continuous, split banks", "continuous", True),
             ("paper's printed weights (bilinear_literal)", "bilinear_literal", False))
    cfg0 = variant(rdp__culling=True)
    stream = ray_stream(cfg0, resolve_geometry(cfg0, None))
    out = []
    for label, interp, split in cases:
        say(f"interpolation: {label} ...")
        timing = machine_timing(variant(rdp__culling=True, vmu__interpolation=interp,
                                        vmu__split_banks=split))
        tier, j = _exact_tier(timing, stream)
        out.append({"variant": label, "interpolation": interp, "split_banks": split,
                    "pvm_cycles_per_ray": timing.pvm_cycles_per_ray,
                    "frame_time_s": j["frame_time_s"], "bottleneck": j["bottleneck"],
                    "tier": tier})
    return out


def _trace(variant, say):
    """The paper's machine on the standard view traced ray by ray: the first
    :data:`~dse.report.data.timeline.GANTT_RAYS` rays and as many in the middle of the
    frame, as ``(window, title)`` pairs."""
    from ..data.timeline import GANTT_RAYS, trace_window
    say("pipeline timeline of the paper's machine (event model, traced) ...")
    cfg = variant(rdp__culling=True)
    stream = ray_stream(cfg, resolve_geometry(cfg, None))
    timing = machine_timing(cfg)
    mid = stream.dispatched // 2
    return ((trace_window(timing, stream, 0, GANTT_RAYS), f"the first {GANTT_RAYS} rays"),
            (trace_window(timing, stream, mid, GANTT_RAYS),
             f"steady state: rays {mid:,} to {mid + GANTT_RAYS - 1:,} of {stream.dispatched:,} "
             f"(labelled 0 to {GANTT_RAYS - 1})"))


FRAME_SCENE = "blobs.yaml"
FRAME_PIXELS = 160


def _frames(variant, say) -> dict:
    """The machine's discrete and continuous frames of ``models/scenes/blobs.yaml`` beside
    the reference renderer's (PSNR of each, and the images under ``_reference`` and
    ``_frames``); ``{"status": "failed", "why"}`` when rendering raised."""
    path = SCENES_DIR / FRAME_SCENE
    try:
        from ...render.emulator import MachineEmulator
        from ...render.reference import render_reference
        from ...render.volumes import synthetic_volume
        from ...io.images import psnr_db
        say(f"frames of models/scenes/{FRAME_SCENE}: reference and machine ...")
        scene = load_scene(path)
        volume = synthetic_volume(scene.volume, str(path))
        n = max(volume.dims)
        ref = render_reference(scene, volume, FRAME_PIXELS, FRAME_PIXELS).rgb
        frames = []
        for interp in ("discrete", "continuous"):
            cfg = variant(volume__n=n, screen__width=FRAME_PIXELS, screen__height=FRAME_PIXELS,
                          vmu__interpolation=interp)
            frames.append((interp, MachineEmulator(cfg, scene, volume, str(path)).render().rgb))
    except Exception as exc:   # the report says what went wrong rather than crash
        return {"status": "failed", "why": f"{type(exc).__name__}: {exc}"}
    return {"status": "done", "scene": f"models/scenes/{FRAME_SCENE}", "n": n,
            "pixels": FRAME_PIXELS,
            "psnr_db": {name: psnr_db(img, ref) for name, img in frames},
            "_reference": ref, "_frames": frames}


def _study(say) -> dict:
    """The renderer's image study (``dse.render.study``): its data and its Markdown."""
    try:
        from ...render.study import run_image_study, study_markdown
        say("the renderer's image study ...")
        data = run_image_study(progress=say)
        md = study_markdown(data)
    except Exception as exc:   # the report says what went wrong rather than crash
        return {"status": "failed", "why": f"{type(exc).__name__}: {exc}"}
    return {"status": "done", "data": data, "markdown": md}


#: Further computations of the reproduction, run after the built-in ones, in
#: order: ``(key, step)`` with ``step(base, variant, say) -> data``, where
#: ``base`` is the machine, ``variant(**{"section__key": value})`` a variant
#: of it and ``say`` the progress callback.  ``data`` lands in the result under
#: ``key`` (in results.json too, unless the key starts with ``_``); a section in
#: :data:`dse.report.reproduce.compose.SECTIONS` reports it.
STEPS: list[tuple[str, Callable]] = [
    ("assumptions", lambda base, variant, say: compute_assumptions(variant, say)),
    ("cost", compute_cost),
]


def compute_reproduction(base: MachineConfig, progress: Callable[[str], None] | None = None,
                         study: bool = True) -> dict:
    """Every number of the reproduction for the machine ``base`` (the tiers are in the
    module docstring), as one dict: the machine, the full-screen and standard-view
    frames, the n x cycle table and its event checks, the fine grid, the scenes, the
    interpolation variants, the VCP's levels, the image study's and the frames'
    status, and the data of each of :data:`STEPS` under its key.  ``progress`` gets a
    line per stage; ``study=False`` leaves the renderer's images out.

    Keys starting with ``_`` hold objects for the figures (traced windows,
    store-format rows, the study's raw output, the frames), not written to
    results.json."""
    say = progress or (lambda m: None)
    data, variant = _variant_maker(base)
    t0 = time.perf_counter()
    say("full-screen frame (culling off), event model ...")
    full = _both(variant(rdp__culling=False))
    say("standard view with culling, event model ...")
    culled = _both(variant(rdp__culling=True))
    table, checks, fine, rows = _grid(variant, say)
    scenes, skipped = _scenes(variant, say)
    interp = _interpolation(variant, say)
    windows = _trace(variant, say)
    st = _study(say) if study else {"status": "absent", "why": "not asked for"}
    frames = _frames(variant, say) if study else {"status": "absent", "why": "not asked for"}
    extra = {key: step(base, variant, say) for key, step in STEPS}
    say(f"done in {time.perf_counter() - t0:.1f} s")
    return {**extra, "tool_version": __version__, "machine": data, "full_screen": full,
            "culled_standard_view": culled, "sweep": table, "event_checks": checks,
            "fine_grid": fine, "scenes": scenes, "scenes_skipped": skipped,
            "interpolation": interp,
            "image_study": {k: v for k, v in st.items() if k in ("status", "why")},
            "vcp_levels": vcp_depth(base.vmu_nodes, base.vcp.arity),
            "frames": {k: v for k, v in frames.items() if not k.startswith("_")},
            "_windows": windows, "_grid_rows": rows, "_study": st, "_frames": frames}


def _json_safe(value):
    """Plain JSON of the study's data: drop wall times and anything not JSON."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()
                if not str(k).endswith("wall_s") and _json_safe(v) is not _SKIP}
    if isinstance(value, (list, tuple)):
        return [v for v in (_json_safe(x) for x in value) if v is not _SKIP]
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    if isinstance(value, float):
        return value if value == value and abs(value) != float("inf") else None
    if isinstance(value, np.generic):
        return _json_safe(value.item())
    return _SKIP


_SKIP = object()


def results_payload(result: dict) -> dict:
    """What results.json holds: every key of ``result`` not starting with ``_``, as plain
    JSON, without wall times, and the image study's data when it ran."""
    payload = json.loads(json.dumps({k: v for k, v in result.items() if not k.startswith("_")}))
    parts = [payload["full_screen"], payload["culled_standard_view"]]
    for part in parts:
        for tier in ("event", "analytic"):
            part[tier].pop("wall_s", None)   # keep the committed results reproducible
    for entry in payload["sweep"]:
        for tier in ("vector", "analytic"):
            entry[tier].pop("wall_s", None)
    st = result.get("_study", {})
    if st.get("status") == "done":
        payload["image_study"]["data"] = _json_safe(st["data"])
    return payload


def run_reproduce(out_dir: Path, model: str | None = None,
                  progress: Callable[[str], None] | None = None, fmt: str = "png",
                  bench: Optional[Path] = None, study: bool = True) -> list[Path]:
    """Compute the reproduction of ``model`` (a machine file; None: the built-in
    defaults) and write it under ``out_dir``: figures in ``fmt``, the benchmark of
    ``bench`` (default ``reports/bench`` when it exists) and the renderer's images
    unless ``study`` is False.  Returns the files written (``index.html`` last).
    InputError (before anything runs) when a given ``bench`` does not exist."""
    from ..data.inputs import find_bench
    from ..document.write import write_report
    from .compose import reproduction_document
    records, files = find_bench(bench)       # a missing --bench fails before the run
    base = load_machine(model)
    result = compute_reproduction(base, progress, study=study)
    result["model_source"] = (f"`{model}`" if model else
                              "the built-in defaults (equal to `models/akashi92.yaml` but for its "
                              "memory part: the cost section names its own parts)")
    doc = reproduction_document(result, bench=records, bench_files=files, fmt=fmt)
    payload = json.dumps(results_payload(result), indent=1, sort_keys=True) + "\n"
    return write_report(doc, Path(out_dir), "reproduce.md", extra={"results.json": payload})
