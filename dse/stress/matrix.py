"""The fixed stress matrix: each category runs its cases and says what held.

Every case ends in one of three outcomes: ``held`` (a valid answer that passed its
checks), ``refused`` (a clean InputError, exit status 2, with its message kept) or
``broken`` (a NaN, an out-of-range value, a failed check, a traceback).  A healthy
build has no broken case.

The categories (:data:`CATEGORIES`):

* ``renderer`` -- extreme opacities, jumps in the transfer function, odd n, thin
  volumes and eyes inside or far away: finite images in [0, 1];
* ``fixed_point`` -- the b-bit VCP's error against its derived bound;
* ``timing`` -- screens, n and memory cycles at their extremes: finite integer
  picosecond frame times, monotone in the memory cycle;
* ``bad_input`` -- hostile YAML through every loading command and hostile volume
  files through ``dse render``: exit 2 with one clean ``error:`` line;
* ``too_large`` -- requests too large for memory: refused before allocating,
  naming the bytes.
"""

from __future__ import annotations

import contextlib
import io
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from ..errors import InputError

from ..io.shipped import models_dir

__all__ = ["CATEGORIES", "run_category"]

#: The paper's machine: the model every loading command of the matrix is given.
MODEL = models_dir() / "akashi92.yaml"


class _Tally:
    """The cases of one category and their outcomes."""
    def __init__(self, name: str) -> None:
        """An empty tally for category ``name``: no case tried yet."""
        self.name, self.tried, self.held, self.refused, self.broken = name, 0, 0, [], []

    def case(self, label: str, fn) -> None:
        """Run one case: ``fn()`` returns None (held) or a string (broken: why)."""
        self.tried += 1
        try:
            why = fn()
        except InputError as exc:
            self.refused.append({"case": label, "why": str(exc)[:300]})
            return
        except Exception as exc:          # a traceback is exactly what a stress run reports
            self.broken.append({"case": label, "why": f"{type(exc).__name__}: {exc}"[:300]})
            return
        if why:
            self.broken.append({"case": label, "why": why})
        else:
            self.held += 1

    def summary(self, **extra) -> dict:
        """The category's counts and its refused and broken cases (with ``extra`` keys)."""
        return {"category": self.name, "tried": self.tried, "held": self.held,
                "refused": len(self.refused), "broken": len(self.broken),
                "refusals": self.refused, "failures": self.broken, **extra}


def _cli(argv) -> tuple[int, str]:
    """Run ``dse ARGV`` in this process; (exit status, what it wrote on stderr)."""
    from ..cli import main
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main([str(a) for a in argv])
    return rc, err.getvalue()


def _image_ok(img) -> str | None:
    """None for an image that is finite and in [0, 1]; else what is wrong."""
    if not np.all(np.isfinite(img.rgb)):
        return "NaN or Inf in the image"
    if img.rgb.min() < 0 or img.rgb.max() > 1 + 1e-12:
        return f"pixel out of [0, 1]: {img.rgb.min()} ... {img.rgb.max()}"
    return None


def renderer() -> dict:
    """Opacities 0 ... 1 (in float64 and 8- and 16-bit words), jumps in the opacity,
    odd n with arity 2 and 3, thin volumes, the eye inside, at the edge and very far:
    every image (machine, both compositing orders, and reference) finite and in
    [0, 1]."""
    from ..config import load_machine
    from ..config.scene import SceneConfig
    from ..render.emulator import MachineEmulator
    from ..render.reference import render_reference
    from ..render.volumes import Volume

    t = _Tally("renderer")
    rng = np.random.default_rng(9)

    def scene(dims, eye, opacity, up=(0, 0, 1)):
        """A scene of a ``dims`` volume seen from ``eye`` with the ``opacity`` points."""
        return SceneConfig.model_validate({
            "camera": {"eye": list(eye), "look_at": [(d - 1) / 2 for d in dims],
                       "up": list(up), "fov_deg": 40},
            "volume": {"dims": list(dims)},
            "transfer": {"color": [[0, 0, 0, 0], [255, 1, 0.8, 0.6]], "opacity": opacity}},
            strict=False)

    def render_case(n, dims, eye, opacity, over=(), up=(0, 0, 1)):
        """A case: the machine's image (tree and sequential compositing) and the
        reference's of a random volume, each finite and in range."""
        def fn():
            vol = Volume(data=rng.integers(0, 256, dims).astype(np.uint8))
            sc = scene(dims, eye, opacity, up)
            cfg = load_machine(None, [("volume.n", n), ("vmu.nodes", n), ("screen.width", 12),
                                      ("screen.height", 10), *over])
            for comp in ("tree", "sequential"):
                bad = _image_ok(MachineEmulator(cfg, sc, vol, composite=comp).render())
                if bad:
                    return f"{comp}: {bad}"
            return _image_ok(render_reference(sc, vol, 12, 10))
        return fn

    for o in (0.0, 1e-300, 0.5, 1 - 1e-16, 1.0):
        for bits in (None, 8, 16):
            over = () if bits is None else (("lut.output_bits", bits), ("vcp.datapath_bits", bits))
            t.case(f"opacity {o!r}, {bits or 'float64'} bits",
                   render_case(12, (12, 11, 10), (30, -25, 20), [[0, o], [255, o]], over))
    for a in (0, 100, 254):
        t.case(f"opacity jump at {a}/{a + 1}", render_case(
            12, (12, 11, 10), (30, -25, 20), [[a, 0.0], [a + 1, 1.0]]))
    for n in (2, 3, 5, 17, 100, 129, 255, 300):
        e = min(n, 12)
        for arity in (2, 3):
            t.case(f"n = {n}, arity {arity}", render_case(
                n, (e, max(2, e - 1), 2), (3 * e, -2 * e, 2 * e), [[0, 0.0], [255, 0.4]],
                (("vcp.arity", arity),)))
    for dims in ((2, 30, 30), (30, 2, 30), (30, 30, 2), (2, 2, 30)):
        t.case(f"thin volume {dims}", render_case(30, dims, (60, -40, 50),
                                                  [[0, 0.0], [255, 1.0]], up=(0, 1, 0)))
    for eye in ((4.0, 5.5, 4.5), (0, 5.5, 4.5), (1e9, 3e8, 2e8)):
        t.case(f"eye at {eye}", render_case(12, (12, 11, 10), eye, [[0, 0.0], [255, 0.6]]))
    return t.summary()


def fixed_point() -> dict:
    """The fixed-point error against word length (8 ... 16 bits) and tree depth (n = 8 ...
    512), beside its bound; the summary's ``table`` has every measurement."""
    from .fixedpoint import fixed_point_errors
    t = _Tally("fixed_point")
    rows = []
    for bits in (8, 10, 12, 16):
        for n in (8, 16, 32, 64, 128, 256, 512):
            def fn(bits=bits, n=n):
                """Both orders' errors finite and within the bound B(n, bits)."""
                r = fixed_point_errors(n, bits)
                rows.append(r)
                if not r["finite"]:
                    return "NaN or Inf"
                if max(r["tree_vs_exact"], r["sequential_vs_exact"]) > r["bound"]:
                    return f"error above the bound: {r}"
                return None
            t.case(f"{bits} bits, n = {n}", fn)
    return t.summary(table=rows)


def timing() -> dict:
    """Screens 1x1 ... 4096^2, n 1 ... 2048, cycles down to 1 ps (analytic tier): finite
    frame times in whole picoseconds, monotone in the memory cycle, and a 100000 x
    100000 screen answered or refused cleanly."""
    from ..api import simulate
    from ..config import load_machine
    t = _Tally("timing")

    def case(over, fidelity="analytic"):
        """A case: the frame time of the defaults with ``over`` is a finite integer
        number of picoseconds."""
        def fn():
            r = simulate(load_machine(None, over), fidelity=fidelity)
            vals = [r.frame_time_s, r.frame_time_ps]
            if not all(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0 for v in vals):
                return f"bad frame time {vals}"
            if not isinstance(r.frame_time_ps, int):
                return "frame time is not integer picoseconds"
            return None
        return fn

    for w, h in ((1, 1), (1, 4096), (3, 7), (511, 513), (4096, 4096)):
        t.case(f"screen {w}x{h}", case([("screen.width", w), ("screen.height", h)]))
    for n in (1, 2, 3, 7, 100, 257, 1000, 2048):
        t.case(f"n = {n}", case([("volume.n", n), ("vmu.nodes", n), ("screen.width", 64),
                                 ("screen.height", 64)]))
    for c in (0.001, 0.01, 1, 1e6):
        t.case(f"cycle {c} ns", case([("memory.cycle_ns", c), ("screen.width", 64),
                                      ("screen.height", 64)]))

    def monotone():
        """The frame time never falls as the memory cycle grows."""
        prev = -1
        for c in (0.001, 1, 25, 100, 190, 1000):
            ft = simulate(load_machine(None, [("memory.cycle_ns", c), ("screen.width", 32),
                                              ("screen.height", 32)]),
                          fidelity="analytic").frame_time_ps
            if ft < prev:
                return f"frame time falls as the memory cycle grows ({c} ns)"
            prev = ft
        return None
    t.case("frame time monotone in memory.cycle_ns", monotone)
    t.case("100000x100000 screen", case([("screen.width", 100000), ("screen.height", 100000)]))
    return t.summary()


HOSTILE_YAML = {
    "billion laughs": "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
        for p, c in zip("abcdefgh", "bcdefghi")),
    "deep nesting": "[" * 10000,
    "python tag": "!!python/object/apply:os.system ['true']\n",
    "NaN": "volume: {n: .nan}\nmemory: {cycle_ns: .nan}\naxes: {memory.cycle_ns: [.nan]}\n",
    "Inf": "memory: {cycle_ns: .inf}\naxes: {memory.cycle_ns: {from: 1, to: 1e999, steps: 2}}\n",
    "huge integer": "volume: {n: 99999999999999999999999999}\nsamples: 10000000000000000\n",
    "unknown key": "frobnicate: 1\nvolume: {nn: 3}\n",
    "wrong types": "volume: {n: [1, 2]}\nscreen: abc\naxes: 5\nparameters: [1]\n",
    "binary": "\x00\x01\x02",
    "endless model": "model: /dev/zero\naxes: {memory.cycle_ns: [1]}\n",
    "empty": "",
}


def bad_input() -> dict:
    """Hostile YAML (:data:`HOSTILE_YAML`) through every loading command (simulate with it
    as model and as scene, sweep, calibrate, render), hostile volume files
    (:func:`dse.stress.volumes.hostile_volume_files`) through render."""
    t = _Tally("bad_input")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for label, text in HOSTILE_YAML.items():
            f = tmp / "h.yaml"
            f.write_text(text)
            for argv in (["simulate", f], ["simulate", MODEL, "--scene", f],
                         ["sweep", f, "--out", tmp / "o", "--quiet"],
                         ["calibrate", f, "--out", tmp / "c", "--quiet"],
                         ["render", MODEL, "--scene", f, "-o", tmp / "x.exr"]):
                def fn(argv=argv):
                    """Exit 2 with one clean ``error:`` message, no traceback."""
                    rc, err = _cli(argv)
                    if rc != 2 or "Traceback" in err or not err.startswith("error:"):
                        return f"exit {rc}: {err[:200]}"
                    return None
                t.case(f"{label}: dse {argv[0]}", fn)
        from .volumes import hostile_volume_files
        for name in hostile_volume_files(tmp):
            scene = tmp / f"{name}.yaml"
            scene.write_text("camera: {eye: [3, -20, 2], look_at: [3, 2, 2]}\n"
                             f"volume: {{path: {name}}}\n")

            def fn(scene=scene):
                """Exit 2, no traceback, and no image written."""
                rc, err = _cli(["render", MODEL, "--scene", scene, "-o", tmp / "v.exr",
                                "--set", "screen.width=8", "--set", "screen.height=8"])
                if rc != 2 or "Traceback" in err or (tmp / "v.exr").exists():
                    return f"exit {rc}: {err[:200]}"
                return None
            t.case(f"volume file {name}", fn)
    return t.summary()


def memory_refusals() -> dict:
    """Requests too large for memory (a 100000 x 100000 screen rendered or simulated on two
    tiers, a 4096^3 volume rendered): refused fast, before allocation, naming the bytes;
    the summary's ``cases`` keep each refusal's message, time and traced peak."""
    import tracemalloc
    t = _Tally("too_large")
    refusals = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        small = tmp / "s.yaml"
        small.write_text("camera: {eye: [8, -30, 8], look_at: [8, 8, 8]}\n"
                         "volume: {synthetic: sphere, size: 16}\n")
        big = tmp / "b.yaml"
        big.write_text("camera: {eye: [2000, -9000, 2000], look_at: [2000, 2000, 2000]}\n"
                       "volume: {synthetic: sphere, size: 4096}\n")
        huge = ["--set", "screen.width=100000", "--set", "screen.height=100000"]
        cases = {
            "render 100000x100000": ["render", MODEL, "--scene", small, "-o", tmp / "x.exr"]
            + huge,
            "simulate 100000x100000 (analytic)": ["simulate", MODEL, "--fidelity", "analytic"]
            + huge,
            "simulate 100000x100000 (event)": ["simulate", MODEL, "--fidelity", "event"] + huge,
            "render a 4096^3 synthetic volume": ["render", MODEL, "--scene", big, "-o",
                                                 tmp / "x.exr", "--set", "volume.n=4096",
                                                 "--set", "vmu.nodes=4096"],
        }
        for label, argv in cases.items():
            def fn(argv=argv, label=label):
                """Exit 2 naming the memory, with under 200 MiB traced before refusing;
                the refusal is kept for the report's table."""
                tracemalloc.start()
                t0 = time.perf_counter()
                try:
                    rc, err = _cli(argv)
                    peak = tracemalloc.get_traced_memory()[1]
                finally:
                    tracemalloc.stop()
                refusals.append({"case": label, "exit": rc, "message": err.strip()[:400],
                                 "seconds": round(time.perf_counter() - t0, 3),
                                 "peak_traced_bytes": peak})
                if rc != 2 or not ("bytes" in err or "GiB" in err):
                    return f"not refused with its memory: exit {rc}: {err[:200]}"
                if peak > 200 << 20:
                    return f"{peak:,} bytes allocated before refusing"
                return None
            t.case(label, fn)
    return t.summary(cases=refusals)


CATEGORIES = {"renderer": renderer, "fixed_point": fixed_point, "timing": timing,
              "bad_input": bad_input, "too_large": memory_refusals}


def run_category(name: str) -> dict:
    """Run the category ``name`` of :data:`CATEGORIES`; its summary (see ``_Tally.summary``)
    with its wall time in seconds."""
    t0 = time.perf_counter()
    out = CATEGORIES[name]()
    out["wall_s"] = round(time.perf_counter() - t0, 2)
    return out
