"""Published figures of peer machines, and the same machines modelled in this framework.

Each :class:`PeerFigure` is one figure from ``/work/shared/reference/peers.md``
(restated here as data, with how sure the source is) together with the model
file and scene that reproduce the machine in this tool, plus any ``--set``
overrides (e.g. the VolumePro scaling to 512^3 with 32 pipelines).  Nothing in
a model file is fitted to its figure: :func:`compare` gives the modelled value,
the published one and the relative error, and docs/variants.md states each.

    python -m dse.peers            # the table (event-exact tiers; a few seconds)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

__all__ = ["PeerFigure", "PeerComparison", "PEERS", "compare", "compare_all", "QUANTITIES"]

#: What a figure measures, and how a timing result gives it.
QUANTITIES = ("frames_per_s", "frame_time_s", "samples_per_s")


@dataclass(frozen=True)
class PeerFigure:
    """One published figure and the configuration that models it."""
    peer: str                   # the machine, as peers.md names it
    quantity: str               # one of QUANTITIES
    published: float            # the figure, in the quantity's unit
    sure: str                   # peers.md's certainty: seen | derived | recalled
    model: str                  # machine model file, relative to the repository root
    scene: Optional[str]        # scene file (relative to the root), None = standard view
    tolerance: float            # relative error the test accepts (docs/variants.md says why)
    overrides: tuple = ()       # (dotted key, value) on top of the model file
    note: str = ""

    @property
    def label(self) -> str:
        over = ", ".join(f"{k}={v}" for k, v in self.overrides)
        return f"{self.peer}" + (f" ({over})" if over else "")


@dataclass(frozen=True)
class PeerComparison:
    """A figure against the model: modelled, published, (modelled - published) / published."""
    figure: PeerFigure
    modelled: float
    frame_time_s: float
    bottleneck: str
    tier: str

    @property
    def published(self) -> float:
        return self.figure.published

    @property
    def rel_error(self) -> float:
        return (self.modelled - self.figure.published) / self.figure.published

    @property
    def within_tolerance(self) -> bool:
        return abs(self.rel_error) <= self.figure.tolerance


PEERS: tuple[PeerFigure, ...] = (
    PeerFigure("Akashi et al. (this machine)", "frame_time_s", 0.025, "seen",
               "models/akashi92.yaml", None, 0.06, (("rdp.culling", False),),
               "every one of the 512 x 512 pixels dispatched; the paper's 25 ms reads "
               "1/4 M as 250,000 (262,144 x 100 ns = 26.2144 ms)"),
    PeerFigure("Akashi et al. (this machine)", "frame_time_s", 0.0262144, "derived",
               "models/akashi92.yaml", None, 0.001, (("rdp.culling", False),),
               "262,144 pixels x 100 ns, the paper's arithmetic done exactly"),
    PeerFigure("VolumePro 500", "frames_per_s", 30.0, "seen",
               "models/volumepro500.yaml", "models/scenes/parallel-256.yaml", 0.02, (),
               "256^3, 4 pipelines at 125 MHz, beam order from a 4-module skewed memory"),
    PeerFigure("VolumePro 500", "samples_per_s", 500e6, "seen",
               "models/volumepro500.yaml", "models/scenes/parallel-256.yaml", 0.02, (),
               "published as more than 500 M samples/s"),
    PeerFigure("Ogata, Pfister et al. (2000)", "frames_per_s", 30.0, "seen",
               "models/volumepro500.yaml", None, 0.02,
               (("volume.n", 512), ("vmu.nodes", 32)),
               "512^3 with 32 pipelines at the VolumePro rate"),
    PeerFigure("Ogata, Pfister et al. (2000)", "frames_per_s", 30.0, "seen",
               "models/volumepro500.yaml", None, 0.02,
               (("volume.n", 1024), ("vmu.nodes", 256), ("screen.width", 64),
                ("screen.height", 64)),
               "1024^3 with 256 pipelines at the VolumePro rate (beams: the screen does "
               "not matter)"),
    PeerFigure("Cube-4 on Teramac (prototype)", "frame_time_s", 0.65, "seen",
               "models/cube4-teramac.yaml", "models/scenes/parallel-128.yaml", 0.20, (),
               "128^3 at 0.96 MHz; 4 pipelines assumed (the pipeline count is not in "
               "peers.md)"),
    PeerFigure("Cube-3", "frames_per_s", 30.0, "derived",
               "models/cube3.yaml", None, 0.02, (),
               "a design target; peers.md derives one 512-voxel beam per ~127 ns from it"),
    PeerFigure("VolumePro 1000", "frames_per_s", 7.45, "derived",
               "models/volumepro1000.yaml", None, 0.02, (),
               "10^9 samples/s on 512^3 before space skipping; 8 modules at 125 MHz "
               "assumed"),
)


def _value(quantity: str, result, cfg, dims) -> float:
    T = result.frame_time_ps * 1e-12
    if quantity == "frame_time_s":
        return T
    if quantity == "frames_per_s":
        return 1.0 / T
    if quantity == "samples_per_s":
        # Every voxel of the volume is one sample in beam order; rays take n each.
        if cfg.rdp.dispatch == "beams":
            samples = dims[0] * dims[1] * dims[2]
        else:
            samples = result.rays_dispatched * cfg.volume.n
        return samples / T
    raise ValueError(f"unknown quantity {quantity!r}; known: {', '.join(QUANTITIES)}")


def compare(fig: PeerFigure, root: Path, fidelity: str = "auto") -> PeerComparison:
    """Model ``fig``'s machine (files under ``root``) and compare with the published value."""
    from .api import simulate
    from .config import load_machine, load_scene
    cfg = load_machine(root / fig.model, list(fig.overrides))
    scene = load_scene(root / fig.scene) if fig.scene else None
    base = (root / fig.scene).parent if fig.scene else None
    r = simulate(cfg, scene, fidelity=fidelity, source=fig.scene or "(standard view)",
                 base_dir=base)
    dims = tuple(r.extra.get("volume_dims") or (cfg.volume.n,) * 3)
    return PeerComparison(fig, _value(fig.quantity, r, cfg, dims), r.frame_time_s,
                          r.frame_bottleneck, r.fidelity)


def compare_all(root: Path, fidelity: str = "auto") -> list[PeerComparison]:
    """Every figure of PEERS against its model."""
    return [compare(f, root, fidelity) for f in PEERS]


def _fmt(q: str, v: float) -> str:
    if q == "frame_time_s":
        return f"{v * 1e3:.4g} ms"
    if q == "samples_per_s":
        return f"{v / 1e6:.4g} M/s"
    return f"{v:.4g} /s"


def table(rows: list[PeerComparison]) -> str:
    """A Markdown table of comparisons (what docs/variants.md shows)."""
    out = ["| peer | figure | published | sure | modelled | error | tolerance |",
           "|---|---|---|---|---|---|---|"]
    for c in rows:
        f = c.figure
        out.append(f"| {f.label} | {f.quantity} | {_fmt(f.quantity, f.published)} | {f.sure} "
                   f"| {_fmt(f.quantity, c.modelled)} | {c.rel_error:+.2%} "
                   f"| ±{f.tolerance:.1%} |")
    return "\n".join(out)


if __name__ == "__main__":
    print(table(compare_all(Path(__file__).resolve().parents[1])))
