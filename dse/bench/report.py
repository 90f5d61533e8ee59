"""The tier benchmark's report: Markdown, JSON and a plot of run time against error.

``bench_markdown`` and ``runtime_error_png`` are pure (a dict in, text or
bytes out); ``write_report`` writes the three files, each to a temporary
file renamed into place, so a half-written report never appears.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

from ..io.atomic import atomic_write
from ..tiers.dispatch import FIDELITIES

__all__ = ["bench_markdown", "runtime_error_png", "write_report", "REPORT_FILES"]

REPORT_FILES = ("summary.md", "summary.json", "runtime_vs_error.png")
#: Every tier, the event model (the reference) drawn last.
_PLOTTED = tuple(f for f in FIDELITIES if f != "event") + ("event",)
_ERROR_FLOOR = 1e-12   # exact results are drawn here on the log axis


def _t(s: float | None) -> str:
    if s is None:
        return "-"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.2f} ms"
    return f"{s * 1e6:.1f} us"


def _e(x: float | None) -> str:
    if x is None:
        return "-"
    return "0 (exact)" if x == 0 else f"{x:.2e}"


def _check_line(name: str, c: dict, what: str, fmt) -> str:
    met = {True: "met", False: "**missed**", None: "not measured"}[c["met"]]
    return f"| {what} | {c['op']} {fmt(c['target'])} | {fmt(c['value'])} | {met} |"


def bench_markdown(r: dict) -> str:
    """The report as Markdown."""
    s = r["tiers"]
    lines = [f"# Fidelity tiers: run time against error{' (quick)' if r['quick'] else ''}",
             "",
             f"Design points: `{r['sweep']}` ({len(r['points'])} points, every tier on every "
             f"point, errors relative to the event tier). {r['python']} on {r['machine']}; "
             f"the whole benchmark took {r['total_s']:.1f} s. Wall times are per frame "
             "question, given the ray stream (building it is the same for every tier: "
             f"median {_t(_median([p['stream_s'] for p in r['points']]))}).",
             "", "## Per tier", "",
             "| tier | wall median | wall worst | error median | error worst |",
             "|---|---|---|---|---|"]
    for tier in ("analytic", "vector", "sampled", "auto"):
        t = s[tier]
        lines.append(f"| {tier} | {_t(t['wall_s_median'])} | {_t(t['wall_s_worst'])} | "
                     f"{_e(t['rel_error_median'])} | {_e(t['rel_error_worst'])} |")
    t = s["event"]
    lines.append(f"| event (reference) | {_t(t['wall_s_median'])} | {_t(t['wall_s_worst'])} "
                 "| 0 | 0 |")
    sm = s["sampled"]
    lines += ["",
              f"Analytic: {s['analytic']['points_per_s_median']:,.0f} design points/s (median "
              "over points; machine timing plus closed form from the ray counts). "
              f"Sampled: {sm['runs']} runs (points x seeds); the 99% interval covered the "
              f"event answer in {sm['coverage']:.1%} of them; half-width median "
              f"{sm['half_width_median']:.2%}, worst {sm['half_width_worst']:.2%}.",
              "", "## Targets", "", "| target | wanted | measured | |", "|---|---|---|---|"]
    c = r["checks"]
    rows = [("analytic_points_per_s", "analytic design points per second", lambda v: f"{v:,.0f}"),
            ("vector_frame_s", "vector: a 512x512 frame (worst single-frame point)", _t),
            ("vector_rel_error", "vector: error against event", _e),
            ("event_frame_s", "event: the paper's 512x512 frame", _t),
            ("kernel_ratio", "event kernel events/s over SimPy's, machine model",
             lambda v: "-" if v is None else f"{v:.2f}x"),
            ("kernel_ratio_tandem", "the same, kernel benchmark's tandem model",
             lambda v: f"{v:.2f}x"),
            ("sampled_speedup", "sampled: times faster than event (worst 512x512 point)",
             lambda v: "-" if v is None else f"{v:.1f}x"),
            ("sampled_coverage", "sampled: interval covers event", lambda v: f"{v:.1%}"),
            ("sampled_half_width", "sampled: half-width (worst)", lambda v: f"{v:.2%}"),
            ("quick_s", "dse bench --quick, whole run", lambda v: f"{v:.0f} s")]
    for key, what, fmt in rows:
        if key in c:
            lines.append(_check_line(key, c[key], what, fmt))
    lines += ["", "## Per point", "",
              "| # | point | rays | event | vector | sampled (err, cover, half) | analytic err "
              "| auto |", "|---|---|---|---|---|---|---|---|"]
    for p in r["points"]:
        sp = p["sampled"]
        lines.append(
            f"| {p['index']} | {p['label']} | {p['rays']:,}"
            f"{' x ' + str(p['frames']) if p['frames'] > 1 else ''} | "
            f"{_t(p['event']['wall_s'])} | "
            f"{_t(p['vector']['wall_s'])}, {_e(p['vector']['rel_error'])} | "
            f"{_t(sp['wall_s'])}: {_e(sp['rel_error'])}, {sp['coverage']:.0%}, "
            f"{sp['half_width']:.2%} | {_e(p['analytic']['rel_error'])} | {p['auto']['chose']} |")
    k = r["kernel"]
    lines += ["", "## Event kernel against SimPy", ""]
    m = k.get("machine", {})
    if "ratio" in m:
        lines.append(f"The machine model on a {m['screen'][0]}x{m['screen'][1]} standard view "
                     f"({m['events']:,} events): dse.sim {m['dse_sim_events_per_s']:,.0f} "
                     f"events/s, SimPy {m['simpy_events_per_s']:,.0f} events/s: "
                     f"{m['ratio']:.2f}x (same frame time: {m['same_frame_time']}).")
    tan = k.get("tandem", {})
    if "ratio" in tan:
        lines.append(f"The kernel benchmark's tandem model ({tan['model']['n_jobs']:,} jobs): "
                     f"dse.sim {tan['dse_sim_events_per_s']:,.0f} events/s, SimPy "
                     f"{tan['simpy_version']} {tan['simpy_events_per_s']:,.0f}: "
                     f"{tan['ratio']:.2f}x.")
    for name in ("machine", "tandem"):
        if "skipped" in k.get(name, {}):
            lines.append(f"{name}: skipped ({k[name]['skipped']}).")
    lines += ["", "## Renderer against VTK", ""]
    rend = r.get("renderer")
    if rend is None:
        lines.append("No renderer benchmark (`dse.bench.render`) in this tree.")
    elif "failed" in rend:
        lines.append(f"The renderer benchmark failed: {rend['failed']}")
    else:
        lines += [f"{rend['size']}^3 volume, {rend['screen']}x{rend['screen']} screen, best of "
                  f"{rend['repeat']}:", "", "| renderer | frame | M samples/s |", "|---|---|---|"]
        for name, row in rend["rows"].items():
            lines.append(f"| {name} | {_t(row['frame_s'])} | {row['samples_per_s'] / 1e6:.1f} |")
    lines += ["", "![run time against error](runtime_vs_error.png)", ""]
    return "\n".join(lines)


def _median(xs: list[float]) -> float | None:
    xs = sorted(xs)
    n = len(xs)
    if not n:
        return None
    return xs[n // 2] if n % 2 else (xs[n // 2 - 1] + xs[n // 2]) / 2


def runtime_error_png(r: dict) -> bytes:
    """Scatter of wall time (x) against error (y), one colour per tier; PNG bytes."""
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    fig = Figure(figsize=(6.4, 4.0), dpi=100)
    ax = fig.add_subplot()
    markers = {"analytic": "o", "vector": "s", "sampled": "^", "auto": "x", "event": "D"}
    for tier in _PLOTTED:
        xs = [p[tier]["wall_s"] for p in r["points"]]
        ys = [max(p[tier].get("rel_error", 0.0), _ERROR_FLOOR) for p in r["points"]]
        ax.scatter(xs, ys, marker=markers[tier], label=tier, alpha=0.75)
        if tier == "sampled":
            hw = [p[tier]["half_width"] for p in r["points"]]
            ax.scatter(xs, hw, marker=markers[tier], facecolors="none", edgecolors="C2",
                       label="sampled: 99% half-width")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per frame question (s)")
    ax.set_ylabel("relative error against event")
    ax.axhline(_ERROR_FLOOR, color="grey", lw=0.5)
    ax.text(ax.get_xlim()[0], _ERROR_FLOOR * 1.6, " exact (0)", fontsize=8, color="grey")
    ax.set_title("Fidelity tiers: run time against error", fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def _plain(obj):
    """numpy scalars as plain numbers (json's fallback)."""
    if hasattr(obj, "item"):
        return obj.item()
    raise TypeError(f"{type(obj).__name__} is not JSON serialisable")


def write_report(out_dir: Path, r: dict) -> list[Path]:
    """Write summary.md, summary.json and runtime_vs_error.png under ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    md = bench_markdown(r).encode()
    js = (json.dumps(r, indent=1, sort_keys=True, default=_plain) + "\n").encode()
    png = runtime_error_png(r)
    paths = [out_dir / name for name in REPORT_FILES]
    for path, data in zip(paths, (md, js, png)):
        atomic_write(path, data)
    return paths
