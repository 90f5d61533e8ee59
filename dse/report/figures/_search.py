"""A search's progress: the normalised hypervolume of each workload's front after each
evaluation (``history.json`` of ``dse optimize``)."""

from __future__ import annotations

from ._style import figure, finish

__all__ = ["history_figure"]


def history_figure(history: dict, name: str, caption: str, fmt: str = "png"):
    """The normalised hypervolume of each workload's front after each evaluation, one
    line per workload, from a parsed ``history.json`` of ``dse optimize``.  Returns the
    Figure ``name.fmt``, or None when no workload has a hypervolume history."""
    series = [(w["workload"], w.get("hypervolume") or []) for w in history["workloads"]]
    series = [(lab, hv) for lab, hv in series if hv]
    if not series:
        return None
    with figure(6.8, 3.2) as fig:
        ax = fig.subplots()
        for lab, hv in series:
            ax.plot(range(1, len(hv) + 1), hv, linewidth=1.4, label=lab)
        ax.set_xlabel("evaluations")
        ax.set_ylabel("normalised hypervolume")
        ax.set_ylim(bottom=0)
        if len(series) > 1:
            ax.legend(frameon=False, loc="lower right")
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="hypervolume after each evaluation")
