"""The sensitivity ranking: each axis's share of the variance of ln(frame time)."""

from __future__ import annotations

from typing import Sequence

from ..data.sensitivity import Sensitivity
from ._style import axis_label, figure, finish

__all__ = ["sensitivity_figure"]


def sensitivity_figure(sens: Sequence[Sensitivity], name: str, caption: str,
                       fmt: str = "png"):
    """Ranked horizontal bars of each axis's variance share (%), its elasticity written
    beside the bar, from ``sens`` (:func:`dse.report.data.sensitivity.sensitivities`,
    ranked already).  Returns the Figure ``name.fmt``, or None when ``sens`` is empty."""
    if not sens:
        return None
    with figure(7.5, 0.42 * len(sens) + 1.2) as fig:
        ax = fig.subplots()
        ys = list(range(len(sens)))[::-1]
        shares = [s.variance_share * 100 for s in sens]
        ax.barh(ys, shares, color="#4c72b0", height=0.6)
        for y, s, v in zip(ys, sens, shares):
            e = "" if s.elasticity is None else f"  elasticity {s.elasticity:+.2f}"
            ax.text(v + 1, y, f"{v:.1f} %{e}", va="center", fontsize=8)
        ax.set_yticks(ys)
        ax.set_yticklabels([axis_label(s.key) for s in sens])
        ax.set_xlim(0, 125)
        ax.set_xticks([0, 25, 50, 75, 100])
        ax.set_xlabel("share of the variance of ln(frame time) explained alone (%)")
        ax.grid(axis="y", visible=False)
        fig.tight_layout()
        return finish(fig, name, caption, fmt, alt="sensitivity ranking")
