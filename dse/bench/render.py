"""Speed of the machine emulator against VTK's fixed-point CPU ray caster, side by side.

    python -m dse.bench.render [--size 256] [--screen 512] [--repeat 3] [--volume blobs]
                               [--scene models/scenes/frog.yaml]

Same volume (a synthetic 256^3 uint8 volume), same transfer function, same camera
(the standard oblique view) and the same 512 x 512 screen for every renderer, in
one process and one run: the emulator's discrete and continuous models (machine
volume.n = the volume's edge, exact Delta-d, float64, every other key as in
models/akashi92.yaml), and vtkFixedPointVolumeRayCastMapper at sample distance 1
(nearest and trilinear).  After one warm-up frame each (compiled loops loaded,
VTK's tables built) the four renderers take turns, one frame each for ``--repeat``
rounds, so that load from other work falls on all of them alike; each figure is
the best of its frames.  A frame of the emulator includes the RDP set-up of every
pixel (its fused float64 loop runs the set-up and the datapath of each band in one pass,
so there is no set-up to reuse).  Samples per second: the emulator's plane samples
(planes each dispatched ray crosses inside the volume, leapt-over ones included);
VTK's are estimated from the geometry as the number of unit steps along each ray's
path through the box.  Prints a table; the
numbers depend on the machine and its load, so they are printed, never asserted.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

__all__ = ["main", "run_benchmark", "BENCH_TRANSFER"]

#: Transfer functions of the benchmark volumes (translucent, black where empty).
BENCH_TRANSFER = {
    "blobs": {"color": [[0, 0, 0, 0], [60, 0.2, 0.4, 1.0], [140, 1.0, 0.6, 0.2],
                        [255, 1, 1, 1]],
              "opacity": [[0, 0.0], [30, 0.0], [120, 0.03], [255, 0.2]]},
    "marschner-lobb": {"color": [[0, 0.1, 0.2, 0.6], [128, 0.9, 0.8, 0.3], [255, 1, 1, 1]],
                       "opacity": [[0, 0.0], [100, 0.0], [140, 0.02], [255, 0.02]]},
}


def _scene(volume: str, size: int):
    """The benchmark's scene: a synthetic ``volume`` of ``size``^3 with its BENCH_TRANSFER,
    seen from the standard view."""
    from ..config.scene import SceneConfig
    from ..geometry.view import standard_scene
    std = standard_scene(size)
    return SceneConfig.model_validate({
        "name": f"bench-{volume}-{size}", "camera": std.camera.model_dump(),
        "volume": {"synthetic": volume, "size": size},
        "transfer": BENCH_TRANSFER[volume]}, strict=False)


def _vtk_samples(camera, width: int, height: int, dims) -> int:
    """Unit steps along every pixel ray's path through the box (VTK's sample count)."""
    from ..geometry.box import slab_interval
    from ..geometry.camera import pixel_rays
    o, d = pixel_rays(camera, width, height)
    t0, t1 = slab_interval(o.reshape(-1, 3), d.reshape(-1, 3), np.asarray(dims, float) - 1)
    length = t1 - np.maximum(t0, 0.0)
    hit = (t1 > 0) & (length >= 0)
    return int(np.sum(np.floor(length[hit]) + 1))


def run_benchmark(volume: str = "blobs", size: int = 256, screen: int = 512,
                  repeat: int = 3, progress=None, scene_path: str | None = None) -> dict:
    """Frame times and sample rates of the emulator and of VTK on one scene (a dict).

    ``scene_path``: a scene file instead of a synthetic benchmark volume (its volume,
    transfer function and camera; the machine's ``volume.n`` is the volume's largest
    edge).  The renderers' frames are interleaved (one frame of each in turn, ``repeat``
    rounds) so that load from other work on the machine falls on all of them alike;
    each figure is the best of its frames.
    """
    from ..config import load_machine
    from ..geometry.camera import camera_from_config
    from ..render.emulator import MachineEmulator
    from ..render.transfer import build_transfer
    from ..render.volumes import synthetic_volume
    from ..render.vtkref import VtkVolumeRender

    say = progress or (lambda msg: None)
    if scene_path is not None:
        from pathlib import Path
        from ..config import load_scene
        from ..io.volume import read_scene_volume
        path = Path(scene_path)
        scene = load_scene(path)
        say(f"reading the volume of {path}")
        vol = read_scene_volume(scene, str(path), path.parent)
        volume, size = scene.name or path.stem, max(vol.dims)
    else:
        scene = _scene(volume, size)
        say(f"building the {size}^3 {volume} volume")
        vol = synthetic_volume(scene.volume)
    cam = camera_from_config(scene.camera)
    frames, info, closers = {}, {}, []
    for interp in ("discrete", "continuous"):
        cfg = load_machine(None, [("volume.n", size), ("screen.width", screen),
                                  ("screen.height", screen), ("vmu.interpolation", interp)])
        t0 = time.perf_counter()
        em = MachineEmulator(cfg, scene, vol, cache_setup=False)
        name = f"emulator {interp}"
        info[name] = {"load_s": time.perf_counter() - t0}

        def frame(em=em, name=name):
            """One timed frame of this emulator; its wall time."""
            img = em.render()
            info[name].update(samples=img.samples, rays=img.rays_dispatched)
            return img.wall_s
        frames[name] = frame
    n_vtk = _vtk_samples(cam, screen, screen, vol.dims)
    tables = build_transfer(scene.transfer)
    for linear in (False, True):
        name = "vtk fixed-point " + ("trilinear" if linear else "nearest")
        r = VtkVolumeRender(vol.data, tables, cam, screen, screen, mapper="fixed",
                            sample_distance=1.0, linear=linear)
        closers.append(r.close)
        frames[name] = r.render
        info[name] = {"samples": n_vtk}
    try:
        say("warm-up frames (compiled loops loaded, VTK's tables built)")
        for fn in frames.values():
            fn()
        best = {name: float("inf") for name in frames}
        for k in range(repeat):
            say(f"round {k + 1} of {repeat}")
            for name, fn in frames.items():
                best[name] = min(best[name], fn())
    finally:
        for close in closers:
            close()
    rows = {name: {"frame_s": best[name], **info[name],
                   "samples_per_s": info[name]["samples"] / best[name]} for name in frames}
    disc = rows["emulator discrete"]["frame_s"]
    cont = rows["emulator continuous"]["frame_s"]
    return {"volume": volume, "size": size, "dims": list(vol.dims), "screen": screen,
            "repeat": repeat,
            "view": "the scene's camera" if scene_path is not None else "standard oblique view",
            "rows": rows,
            "speedup_discrete_vs_vtk_nearest": rows["vtk fixed-point nearest"]["frame_s"] / disc,
            "speedup_continuous_vs_vtk_trilinear":
                rows["vtk fixed-point trilinear"]["frame_s"] / cont,
            "continuous_over_discrete": cont / disc}


def format_table(res: dict) -> str:
    """A :func:`run_benchmark` result as a small text table: a row per renderer (frame
    time, samples, samples per second) and the speed-ups."""
    dims = "x".join(str(d) for d in res.get("dims", [res["size"]] * 3))
    lines = [f"{dims} {res['volume']} -> {res['screen']}x{res['screen']}, best of "
             f"{res['repeat']} interleaved frames ({res.get('view', 'standard oblique view')})",
             f"{'renderer':30s} {'frame s':>9s} {'samples':>12s} {'M samples/s':>12s}"]
    for name, row in res["rows"].items():
        lines.append(f"{name:30s} {row['frame_s']:9.4f} {row['samples']:12,d} "
                     f"{row['samples_per_s'] / 1e6:12.1f}")
    lines.append(f"discrete emulator vs VTK nearest: {res['speedup_discrete_vs_vtk_nearest']:.2f}x "
                 f"faster; continuous vs VTK trilinear: "
                 f"{res['speedup_continuous_vs_vtk_trilinear']:.2f}x faster; continuous / "
                 f"discrete frame time: {res['continuous_over_discrete']:.2f}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """``python -m dse.bench.render`` (the module docstring): prints a table per volume or
    scene (JSON with --json); exit status 0, 2 for an input error."""
    p = argparse.ArgumentParser(prog="python -m dse.bench.render", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--size", type=int, default=256, help="volume edge (default 256)")
    p.add_argument("--screen", type=int, default=512, help="screen edge (default 512)")
    p.add_argument("--repeat", type=int, default=3, help="timed frames each (default 3)")
    p.add_argument("--volume", choices=sorted(BENCH_TRANSFER), action="append",
                   help="benchmark volume (repeatable; default: blobs and marschner-lobb)")
    p.add_argument("--scene", action="append", metavar="FILE",
                   help="a scene file (its volume, transfer function and camera; repeatable; "
                        "instead of the synthetic volumes unless --volume is given too)")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    args = p.parse_args(argv)
    say = lambda msg: print(f"  ... {msg}", file=sys.stderr, flush=True)  # noqa: E731
    from ..errors import InputError
    try:
        volumes = args.volume or ([] if args.scene else ["blobs", "marschner-lobb"])
        results = [run_benchmark(v, args.size, args.screen, args.repeat, say)
                   for v in volumes]
        results += [run_benchmark(screen=args.screen, repeat=args.repeat, progress=say,
                                  scene_path=f) for f in (args.scene or [])]
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        import json
        print(json.dumps(results, indent=1))
    else:
        print("\n\n".join(format_table(r) for r in results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
