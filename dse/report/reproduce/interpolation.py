"""The reproduction report's section on discrete against continuous interpolation.

What each model costs the PVM comes from ``r["interpolation"]`` (cycles per ray
and frame time, exact tier); the image error from ``r["_frames"]`` (the
machine's frames of ``models/scenes/blobs.yaml`` beside the float64 reference,
with their PSNR) and ``r["_study"]`` (the renderer's image study: its data
drawn by :func:`~dse.report.reproduce.study.study_figures`, its Markdown read
into blocks).  Either may be absent (``--no-images``) or failed, and the
section says so."""

from __future__ import annotations

from ..document import Document, blocks_from_markdown
from .figures import bars_figure
from .sections import fmt_ms
from .study import frames_figure, study_figures

__all__ = ["interpolation_section"]


def interpolation_section(doc: Document, r: dict, fmt: str) -> None:
    """Discrete against continuous: what each interpolation model costs the PVM (a table
    and a bar chart), then the image error: the machine's frames beside the reference
    and, when it ran, the renderer's image study (its figures and its Markdown)."""
    rows = r.get("interpolation") or []
    if not rows:
        return
    doc.h2("Discrete against continuous: cost and image error")
    doc.p("The continuous model reads the 4 voxels around each sample on its plane "
          "(bilinear, instead of trilinear's 8). On single-ported banks that is 4 memory "
          "cycles per plane, so the PVM needs 4 cycles per ray; banks split by coordinate "
          "parity read the 4 at once (`vmu.split_banks`). The paper's printed weights "
          "(`bilinear_literal`, with its extra -2xy) cost the same as the continuous model. "
          "Standard view, culling on:")
    base = rows[0]["frame_time_s"]
    doc.table(("model", "PVM cycles per ray", "frame time", "frames/s", "against discrete",
               "bottleneck", "tier"),
              [(x["variant"], str(x["pvm_cycles_per_ray"]), fmt_ms(x["frame_time_s"]),
                f"{1 / x['frame_time_s']:.2f}", f"{x['frame_time_s'] / base:.3f}x",
                x["bottleneck"], x["tier"]) for x in rows])
    doc.figure(bars_figure([x["variant"] for x in rows],
                           [("frame time", [x["frame_time_s"] * 1e3 for x in rows],
                             "#0072B2")],
                           "interpolation", "Frame time of each interpolation model (ms), "
                           "standard view with culling.", fmt))
    st = r.get("_study") or {}
    doc.h3("Image error")
    fr = r.get("_frames") or {}
    if fr.get("status") == "done":
        psnr = fr["psnr_db"]
        shown = ", ".join(f"{k} {v:.2f} dB" if v is not None else f"{k} identical"
                          for k, v in psnr.items())
        doc.p(f"The machine's frames of `{fr['scene']}` (n = {fr['n']}, "
              f"{fr['pixels']} x {fr['pixels']} screen) beside the float64 reference ray "
              f"caster, and where they differ. PSNR against the reference: {shown}.")
        doc.figure(frames_figure(fr["_reference"], fr["_frames"],
                                 f"The reference and the machine's discrete and continuous "
                                 f"frames of {fr['scene']} (sRGB-encoded for display), and "
                                 "maps of the error.", fmt))
    elif fr.get("why"):
        doc.p(f"No frames: {fr['why']}.")
    if st.get("status") == "done":
        doc.p("From the renderer's image study (`dse.render.study`): the machine's images "
              "against a reference ray caster over view angles, Δd tables and word lengths.")
        for f in study_figures(st.get("data") or {}, fmt):
            doc.figure(f)
        doc.add(*blocks_from_markdown(st.get("markdown") or "", top_level=4))
    else:
        why = st.get("why") or r.get("image_study", {}).get("why", "not run")
        doc.p(f"The image study is not reported: {why}. The timing above does not depend "
              "on it.")
