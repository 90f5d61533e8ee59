"""Figures of the renderer's image study and of rendered frames (no rendering here).

* :func:`study_figures` draws what ``dse.render.study.run_image_study`` returns
  (PSNR against view angle, against the number of Δd tables and against word
  length); a part the result lacks is left out.
* :func:`frames_figure` shows the machine's frames beside the reference, with
  maps of the error, from RGB arrays the renderer made.
* the image error they show is :func:`dse.io.images.psnr_db`, over linear RGB with
  peak 1.

Images are linear RGB in [0, 1]; they are sRGB-encoded (:func:`to_display`)
only to be looked at, never to be compared."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...io.images import psnr_db
from ..figures import figure, finish

__all__ = ["study_figures", "frames_figure"]

_MODEL_STYLE = {"discrete": ("#0072B2", "o"), "continuous": ("#D55E00", "s"),
                "literal": ("#009E73", "^")}


def to_display(rgb: np.ndarray) -> np.ndarray:
    """Linear RGB in [0, 1] -> sRGB-encoded (clipped), for looking at."""
    x = np.clip(np.asarray(rgb, dtype=float), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def _views_figure(views: Sequence[dict], fmt: str):
    """PSNR against the view angle, one panel per scene, one line per interpolation model."""
    scenes = sorted({v["scene"] for v in views})
    with figure(4.4 * len(scenes) + 1.6, 3.4) as fig:
        axs = fig.subplots(1, len(scenes), squeeze=False)[0]
        for ax, s in zip(axs, scenes):
            pts = sorted((v for v in views if v["scene"] == s), key=lambda v: v["angle_deg"])
            for model, (color, marker) in _MODEL_STYLE.items():
                ys = [v.get(f"{model}_psnr_db") for v in pts]
                xs = [v["angle_deg"] for v, y in zip(pts, ys) if y is not None]
                ys = [y for y in ys if y is not None]
                if ys:
                    ax.plot(xs, ys, marker=marker, color=color, label=model
                            if model != "literal" else "paper's printed formula")
            ax.set_title(s, loc="left")
            ax.set_xlabel("view angle about z (degrees)")
            ax.set_xticks(sorted({v["angle_deg"] for v in pts}))
        axs[0].set_ylabel("PSNR against the reference (dB)")
        axs[-1].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        fig.tight_layout()
        return finish(fig, "study-views", "PSNR of the machine's image against the reference "
                      "as the view turns from axis-aligned (0 degrees) to diagonal (45 "
                      "degrees): discrete and continuous models and the paper's printed "
                      "bilinear weights.", fmt, alt="PSNR against view angle")


def _tables_figure(tables: Sequence[dict], fmt: str):
    """PSNR of the continuous model against the number of Δd tables, exact Δd as a thin line; None
    without such rows."""
    rows = [t for t in tables if isinstance(t.get("levels"), int)
            and t.get("psnr_vs_reference_db") is not None]
    if not rows:
        return None
    with figure(6.8, 3.6) as fig:
        ax = fig.subplots()
        keys = sorted({(t["scene"], t["angle_deg"]) for t in rows})
        for k, (s, a) in enumerate(keys):
            pts = sorted((t for t in rows if (t["scene"], t["angle_deg"]) == (s, a)),
                         key=lambda t: t["levels"])
            ax.plot([t["levels"] for t in pts], [t["psnr_vs_reference_db"] for t in pts],
                    marker="o", linestyle=("-", "--", "-.", ":")[k % 4],
                    label=f"{s}, {a} degrees")
            exact = [t for t in tables if (t["scene"], t["angle_deg"]) == (s, a)
                     and t.get("levels") == "exact" and t.get("psnr_vs_reference_db")]
            if exact:
                ax.axhline(exact[0]["psnr_vs_reference_db"], color=ax.lines[-1].get_color(),
                           linewidth=0.8, alpha=0.5)
        ax.set_xscale("log", base=2)
        levels = sorted({t["levels"] for t in rows})
        ax.set_xticks(levels)
        ax.set_xticklabels([str(v) for v in levels])
        ax.minorticks_off()
        ax.set_xlabel("Δd tables in the LUT (lut.delta_d_levels)")
        ax.set_ylabel("PSNR against the reference (dB)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        fig.tight_layout()
        return finish(fig, "study-delta-d", "PSNR of the continuous model against the number "
                      "of step-length (Δd) tables; thin lines: exact Δd.", fmt,
                      alt="PSNR against Delta-d tables")


def _bits_figure(bits: Sequence[dict], fmt: str):
    """PSNR of fixed-point words against float64, per word length and part (LUT, VCP, both); None
    without rows."""
    if not bits:
        return None
    scenes = sorted({b["scene"] for b in bits})
    with figure(4.4 * len(scenes) + 1.6, 3.4) as fig:
        axs = fig.subplots(1, len(scenes), squeeze=False)[0]
        for ax, s in zip(axs, scenes):
            pts = sorted((b for b in bits if b["scene"] == s), key=lambda b: b["bits"])
            for part, color, style, width in (("lut", "#009E73", "-", 1.3),
                                              ("vcp", "#D55E00", "-", 3.0),
                                              ("both", "#000000", "--", 1.1)):
                ys = [b.get(f"{part}_psnr_vs_float64_db") for b in pts]
                xs = [b["bits"] for b, y in zip(pts, ys) if y is not None]
                ys = [y for y in ys if y is not None]
                if ys:
                    # VCP-only and both often coincide: a wide line under a dashed one.
                    ax.plot(xs, ys, marker="o", color=color, linestyle=style, linewidth=width,
                            markersize=3 if part == "both" else 5,
                            label={"lut": "LUT output only", "vcp": "VCP datapath only",
                                   "both": "both"}[part])
            ax.set_xticks(sorted({b["bits"] for b in pts}))
            ax.set_title(s, loc="left")
            ax.set_xlabel("word length (bits)")
        axs[0].set_ylabel("PSNR against float64 (dB)")
        axs[-1].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        fig.tight_layout()
        return finish(fig, "study-bits", "PSNR of fixed-point words against the float64 "
                      "machine (continuous model); identical images are not drawn.", fmt,
                      alt="PSNR against word length")


def study_figures(result: dict, fmt: str = "png") -> list:
    """The figures of the image study's ``result`` (:func:`dse.render.study.run_image_study`):
    PSNR against view angle, Δd tables and word length, for the parts it has.
    Returns the list of Figures."""
    out = []
    if result.get("views"):
        out.append(_views_figure(result["views"], fmt))
    if result.get("delta_d_tables"):
        out.append(_tables_figure(result["delta_d_tables"], fmt))
    if result.get("bit_widths"):
        out.append(_bits_figure(result["bit_widths"], fmt))
    return [f for f in out if f is not None]


def frames_figure(reference: np.ndarray, frames: Sequence[tuple[str, np.ndarray]], title: str,
                  fmt: str = "png"):
    """The reference and each ``(name, RGB image)`` of ``frames`` (sRGB-encoded, cropped to
    where the reference has content, titled with the whole frame's PSNR), and below
    each machine frame the map of its mean absolute error.  Returns the Figure
    ``frames.fmt`` with ``title`` as its caption."""
    from matplotlib.colors import Normalize
    k = len(frames)
    # PSNR of the whole frames (before the crop below), as the report's text gives it.
    psnrs = [psnr_db(img, reference) for _, img in frames]
    # Crop every image to where the reference has content (with a margin): the volume
    # may fill a small part of the screen.
    lit = np.argwhere(np.asarray(reference).max(axis=2) > 1e-4)
    if lit.size:
        h, w = reference.shape[:2]
        (y0, x0), (y1, x1) = lit.min(axis=0), lit.max(axis=0)
        m = max(4, int(0.08 * max(y1 - y0, x1 - x0)))
        ys = slice(max(0, y0 - m), min(h, y1 + m + 1))
        xs = slice(max(0, x0 - m), min(w, x1 + m + 1))
        reference = reference[ys, xs]
        frames = [(name, img[ys, xs]) for name, img in frames]
    errs = [np.abs(np.asarray(img, float) - np.asarray(reference, float)).mean(axis=2)
            for _, img in frames]
    top = max(float(e.max()) for e in errs) or 1.0
    with figure(3.0 * (k + 1) + 0.8, 6.4) as fig:
        axs = fig.subplots(2, k + 1, squeeze=False)
        panels = [("reference", reference)] + list(frames)
        for j, (ax, (name, img)) in enumerate(zip(axs[0], panels)):
            ax.imshow(to_display(img), interpolation="nearest")
            p = None if j == 0 else psnrs[j - 1]
            ax.set_title(name + ("" if j == 0 else
                                 f"\nPSNR {p:.2f} dB" if p is not None else "\nidentical"),
                         fontsize=9)
        axs[1][0].text(0.5, 0.5, "mean |machine - reference|\nover R, G, B\n(linear)",
                       ha="center", va="center", fontsize=9, transform=axs[1][0].transAxes)
        im = None
        for ax, e in zip(axs[1][1:], errs):
            im = ax.imshow(e, cmap="magma", norm=Normalize(0, top), interpolation="nearest")
        for ax in axs.ravel():
            ax.set_xticks([])
            ax.set_yticks([])
            ax.grid(False)
            for sp in ax.spines.values():
                sp.set_visible(False)
        if im is not None:
            cb = fig.colorbar(im, ax=list(axs[1][1:]), fraction=0.04, pad=0.02)
            cb.set_label("error (linear RGB)")
        return finish(fig, "frames", title, fmt, alt="machine frames beside the reference")
