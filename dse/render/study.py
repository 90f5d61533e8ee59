"""The image-error study: how far the machine's image is from a correct rendering.

The paper leaves open how much error its principal-axis sampling causes.  This
study measures it on small synthetic scenes (pure computation: no file is read or
written), against the float64 reference renderer:

1. PSNR of the discrete and continuous models (and the paper's literal printed
   bilinear formula) as a perspective view turns about the z axis from axis-aligned
   (0 degrees) to the diagonal of the xy plane (45 degrees, Delta-d = sqrt 2 at the
   centre);
2. the effect of quantising Delta-d to a number of LUT tables (continuous model);
3. the effect of the LUT-output and VCP word lengths (8, 10, 12, 16 bits; continuous);
4. how converged the reference itself is (step h against h/2).

PSNR = 20 log10(1 / RMS) over linear RGB in [0, 1], all pixels (background included).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["run_image_study", "study_markdown", "STUDY_SETTINGS"]

#: The study's fixed settings (recorded in its result).
STUDY_SETTINGS = {
    "size": 64,                 # volume edge, voxels (machine volume.n = size)
    "screen": 128,              # screen edge, pixels
    "angles_deg": [0, 15, 30, 45],
    "distance_per_size": 2.6,   # eye distance from the volume centre / size
    "fov_deg": 30.0,
    "reference_step": 0.25,
    "delta_d_levels": [1, 2, 4, 8, 16, 64],
    "delta_d_angles_deg": [30, 45],
    "bits": [8, 10, 12, 16],
    "bits_angle_deg": 30,
}

_SCENES = {
    "blobs": {"volume": {"synthetic": "blobs", "params": {"count": 6, "seed": 1}},
              "transfer": {"color": [[0, 0, 0, 0], [60, 0.2, 0.4, 1.0], [140, 1.0, 0.6, 0.2],
                                     [255, 1, 1, 1]],
                           "opacity": [[0, 0.0], [30, 0.0], [120, 0.06], [255, 0.3]]}},
    "marschner-lobb": {"volume": {"synthetic": "marschner-lobb"},
                       "transfer": {"color": [[0, 0.1, 0.2, 0.6], [128, 0.9, 0.8, 0.3],
                                              [255, 1, 1, 1]],
                                    "opacity": [[0, 0.0], [100, 0.0], [140, 0.08],
                                                [255, 0.08]]}},
}


def _psnr(a: np.ndarray, b: np.ndarray) -> float | None:
    """PSNR of ``a`` against ``b`` in dB (:func:`dse.io.images.psnr_db`) rounded to 0.01;
    None when identical."""
    from ..io.images import psnr_db
    db = psnr_db(a, b)
    return None if db is None else round(db, 2)


def _scene(name: str, angle_deg: float, s: dict):
    """The study's scene ``name`` (of _SCENES) seen from ``angle_deg`` about the z axis
    through the volume's centre, with the settings ``s``."""
    from ..config.scene import SceneConfig
    n = s["size"]
    c = (n - 1) / 2.0
    th = math.radians(angle_deg)
    d = s["distance_per_size"] * n
    eye = [c + d * math.sin(th), c - d * math.cos(th), c]
    spec = _SCENES[name]
    return SceneConfig.model_validate({
        "name": f"study-{name}-{angle_deg}",
        "camera": {"eye": eye, "look_at": [c, c, c], "up": [0, 0, 1],
                   "fov_deg": s["fov_deg"], "projection": "perspective"},
        "volume": {**spec["volume"], "size": n},
        "transfer": spec["transfer"],
        "render": {"reference_step": s["reference_step"]}}, strict=False)


def _machine(s: dict, **over):
    """The study's machine (volume.n = size, the study's screen) with overrides
    ``a__b=value`` for key a.b."""
    from ..config import load_machine
    base = [("volume.n", s["size"]), ("screen.width", s["screen"]),
            ("screen.height", s["screen"])]
    return load_machine(None, base + [(k.replace("__", "."), v) for k, v in over.items()])


def run_image_study(progress=None) -> dict:
    """Measure the machine's image error against the reference (the module docstring's four
    parts); ``progress`` is called with a message per step.  Returns a JSON-safe dict:
    ``settings`` (:data:`STUDY_SETTINGS`), ``views`` (a row per scene and angle: PSNR of
    each sampling model), ``delta_d_tables``, ``bit_widths``, ``reference_convergence``
    and ``notes``; PSNRs in dB, None where two images are identical."""
    from .emulator import MachineEmulator
    from .reference import render_reference
    from .volumes import synthetic_volume

    s = dict(STUDY_SETTINGS)
    say = progress or (lambda msg: None)
    views, tables, bits, conv = [], [], [], []
    for name in _SCENES:
        volume = synthetic_volume(_scene(name, 0, s).volume)
        for angle in s["angles_deg"]:
            say(f"image study: {name} at {angle} degrees")
            scene = _scene(name, angle, s)
            ref = render_reference(scene, volume, s["screen"], s["screen"]).rgb
            imgs = {m: MachineEmulator(_machine(s, vmu__interpolation=m), scene,
                                       volume).render().rgb
                    for m in ("discrete", "continuous", "bilinear_literal")}
            lit_mean = float(imgs["bilinear_literal"].mean())
            cont_mean = float(imgs["continuous"].mean())
            views.append({
                "scene": name, "angle_deg": angle,
                "discrete_psnr_db": _psnr(imgs["discrete"], ref),
                "continuous_psnr_db": _psnr(imgs["continuous"], ref),
                "literal_psnr_db": _psnr(imgs["bilinear_literal"], ref),
                "literal_vs_continuous_psnr_db": _psnr(imgs["bilinear_literal"],
                                                       imgs["continuous"]),
                "literal_brightness_ratio": round(lit_mean / cont_mean, 4) if cont_mean else None,
            })
            if angle in s["delta_d_angles_deg"]:
                exact = imgs["continuous"]
                for levels in s["delta_d_levels"]:
                    img = MachineEmulator(_machine(s, vmu__interpolation="continuous",
                                                   lut__delta_d_levels=levels),
                                          scene, volume).render().rgb
                    tables.append({"scene": name, "angle_deg": angle, "levels": levels,
                                   "psnr_vs_reference_db": _psnr(img, ref),
                                   "psnr_vs_exact_db": _psnr(img, exact)})
                tables.append({"scene": name, "angle_deg": angle, "levels": "exact",
                               "psnr_vs_reference_db": _psnr(exact, ref),
                               "psnr_vs_exact_db": None})
            if angle == s["bits_angle_deg"]:
                say(f"image study: {name} word lengths")
                f64 = imgs["continuous"]
                for b in s["bits"]:
                    row = {"scene": name, "bits": b}
                    for label, over in (("lut", {"lut__output_bits": b}),
                                        ("vcp", {"vcp__datapath_bits": b}),
                                        ("both", {"lut__output_bits": b,
                                                  "vcp__datapath_bits": b})):
                        img = MachineEmulator(_machine(s, vmu__interpolation="continuous",
                                                       **over), scene, volume).render().rgb
                        row[f"{label}_psnr_vs_reference_db"] = _psnr(img, ref)
                        row[f"{label}_psnr_vs_float64_db"] = _psnr(img, f64)
                    bits.append(row)
                say(f"image study: {name} reference convergence")
                half = render_reference(scene, volume, s["screen"], s["screen"],
                                        step=s["reference_step"] / 2).rgb
                conv.append({"scene": name, "angle_deg": angle, "step": s["reference_step"],
                             "psnr_h_vs_half_db": _psnr(ref, half)})
    return {"settings": s, "views": views, "delta_d_tables": tables, "bit_widths": bits,
            "reference_convergence": conv,
            "notes": ["PSNR in dB over linear RGB, peak 1, all pixels; None means identical",
                      "views turn about z around the volume centre; 0 degrees looks along +y",
                      "machine: volume.n = size, exact Delta-d and float64 unless stated",
                      "continuous model for the Delta-d and word-length tables"]}


def _cell(x) -> str:
    """A table cell: "identical" for None, a float to 0.01."""
    if x is None:
        return "identical"
    return f"{x:.2f}" if isinstance(x, float) else str(x)


def study_markdown(result: dict) -> str:
    """The Markdown tables of a :func:`run_image_study` result: the sampling models against
    the view angle, the number of Delta-d tables, the word lengths, and the reference's
    convergence."""
    s = result["settings"]
    out = [f"Volumes {s['size']}^3 (machine volume.n = {s['size']}), screen "
           f"{s['screen']}x{s['screen']}, perspective ({s['fov_deg']} degree field of view, eye "
           f"at {s['distance_per_size']} x size from the centre), reference step "
           f"{s['reference_step']} voxel. PSNR in dB against the float64 reference (higher "
           "is better).", "",
           "**Sampling model against the view angle**", "",
           "| scene | view | discrete | continuous | literal formula | literal vs continuous "
           "| literal brightness |", "|---|---|---|---|---|---|---|"]
    for v in result["views"]:
        out.append(f"| {v['scene']} | {v['angle_deg']} deg | {_cell(v['discrete_psnr_db'])} | "
                   f"{_cell(v['continuous_psnr_db'])} | {_cell(v['literal_psnr_db'])} | "
                   f"{_cell(v['literal_vs_continuous_psnr_db'])} | "
                   f"{_cell(v['literal_brightness_ratio'])} |")
    out += ["", "**Number of Delta-d tables (continuous model)**", "",
            "| scene | view | tables | vs reference | vs exact Delta-d |", "|---|---|---|---|---|"]
    for t in result["delta_d_tables"]:
        out.append(f"| {t['scene']} | {t['angle_deg']} deg | {t['levels']} | "
                   f"{_cell(t['psnr_vs_reference_db'])} | "
                   f"{'-' if t['levels'] == 'exact' else _cell(t['psnr_vs_exact_db'])} |")
    out += ["", f"**Word lengths (continuous model, {s['bits_angle_deg']} degree view)**", "",
            "| scene | bits | LUT only: vs ref / vs float64 | VCP only: vs ref / vs float64 | "
            "both: vs ref / vs float64 |", "|---|---|---|---|---|"]
    for b in result["bit_widths"]:
        cells = [f"{_cell(b[f'{k}_psnr_vs_reference_db'])} / "
                 f"{_cell(b[f'{k}_psnr_vs_float64_db'])}" for k in ("lut", "vcp", "both")]
        out.append(f"| {b['scene']} | {b['bits']} | " + " | ".join(cells) + " |")
    out += ["", "**Reference convergence**", "", "| scene | view | step h | PSNR h vs h/2 |",
            "|---|---|---|---|"]
    for c in result["reference_convergence"]:
        out.append(f"| {c['scene']} | {c['angle_deg']} deg | {c['step']} | "
                   f"{_cell(c['psnr_h_vs_half_db'])} |")
    return "\n".join(out) + "\n"
