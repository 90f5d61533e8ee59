"""Published figures of peer machines, and the same machines modelled in this framework.

Each :class:`PeerFigure` is one published figure, cited by its publication
(:data:`SOURCES`: authors, title, venue, year, page), with the model file and
scene that reproduce the machine in this tool and any ``--set`` overrides
(e.g. the VolumePro scaling to 512^3 with 32 pipelines).  Nothing in a model
file is fitted to its figure.

Each figure has a *role*.  A ``check`` is a figure that the model's inputs
(other published figures: clock, pipeline count, volume size) already
determine by arithmetic: it checks that the mechanism reproduces that
arithmetic, no more, and carries a tolerance for the published figure's
rounding.  A ``prediction`` is a figure the inputs do not determine: only
such a figure tests the model out of sample; its error is reported as it is,
with no tolerance chosen after seeing it.  A peer without a prediction has
"no out-of-sample figure" (:func:`predictions_table`).

    python -m dse.report.reproduce.peers            # both tables (event-exact tiers; a few seconds)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .paper import PAPER_FRAME_S

__all__ = ["PeerFigure", "PeerComparison", "PEERS", "SOURCES", "compare", "compare_all",
           "QUANTITIES", "ROLES", "table", "predictions_table"]

#: What a figure measures, and how a timing result gives it.
QUANTITIES = ("frames_per_s", "frame_time_s", "samples_per_s")
#: A figure the inputs determine (check) or one they do not (prediction).
ROLES = ("check", "prediction")

#: The publications the figures come from: key -> citation, and where the figure is.
SOURCES: dict[str, str] = {
    "akashi": "Akashi, Kitasuka, Susukita, Mori, Nakashima, Tomita (Kyoto University), "
              "\"A Parallel Computer Architecture for Volume Rendering\", early 1990s: the "
              "performance estimate (512 x 512 = 1/4 Mpixel, one pixel per 100 ns memory "
              "cycle, 25 ms per frame)",
    "volumepro500": "H. Pfister, J. Hardenbergh, J. Knittel, H. Lauer, L. Seiler, \"The "
                    "VolumePro Real-Time Ray-Casting System\", Proc. SIGGRAPH 99, ACM, 1999, "
                    "pp. 251-260; abstract, p. 251 (more than 500 million samples/s, 256^3 at "
                    "30 frames/s); 4 pipelines at 125 MHz in the body of the paper (page not "
                    "checked here)",
    "ogata": "Ogata, Pfister et al. (2000): 30 Hz for 256^3 / 512^3 / 1024^3 with 4 / 32 / "
             "256 pipelines, from a secondary listing (title and page not verified "
             "here; compare M. Ogata, T. Ohkami, H. C. Lauer, H. Pfister, \"A "
             "Real-Time Volume Rendering Architecture Using an Adaptive Resampling Scheme for "
             "Parallel and Perspective Projections\", IEEE Symp. Volume Visualization 1998, "
             "pp. 31-38)",
    "cube4-teramac": "U. Kanus, M. Meissner, W. Strasser, H. Pfister, A. Kaufman, R. Amerson, "
                     "R. Carter, B. Culbertson, P. Kuekes, G. Snider, \"Implementations of "
                     "Cube-4 on the Teramac Custom Computing Machine\", Computers & Graphics "
                     "21(2), 1997, pp. 199-208; abstract, p. 199 (128^3 in 0.65 s at 0.96 MHz); "
                     "first in Proc. Eurographics Workshop on Graphics Hardware 1996, "
                     "pp. 133-143",
    "cube3": "H. Pfister, A. Kaufman, T. Chiueh, \"Cube-3: A Real-Time Architecture for "
             "High-Resolution Volume Visualization\", Proc. 1994 Symp. Volume Visualization, "
             "ACM, pp. 75-82 (512^3 x 16 bit at about 30 frames/s, a design target; page of "
             "the figure not checked here)",
    "volumepro1000": "Y. Wu, V. Bhatia, H. Lauer, L. Seiler, \"Shear-Image Order Ray Casting "
                     "Volume Rendering\", Proc. ACM Symp. Interactive 3D Graphics 2003, "
                     "pp. 152-162 (VolumePro 1000: 10^9 samples/s; page of the figure not "
                     "checked here)",
}


@dataclass(frozen=True)
class PeerFigure:
    """One published figure and the configuration that models it."""
    peer: str                   # the machine
    quantity: str               # one of QUANTITIES
    published: float            # the figure, in the quantity's unit
    sure: str                   # seen (read in the source) | derived (arithmetic on seen figures)
    model: str                  # machine model file, relative to the repository root
    scene: Optional[str] = None  # scene file (relative to the root), None = standard view
    tolerance: Optional[float] = None  # check: relative error accepted (the figure's
    #                             rounding); prediction: None (reported, not passed or failed)
    overrides: tuple = ()       # (dotted key, value) on top of the model file
    note: str = ""
    role: str = "check"         # one of ROLES
    source: str = ""            # key of SOURCES
    figure_text: str = ""       # the figure as the source states it
    inputs: str = ""            # the published figures the model takes as inputs

    @property
    def label(self) -> str:
        """The peer's name with its overrides, as the tables write it."""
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
        """The published figure."""
        return self.figure.published

    @property
    def rel_error(self) -> float:
        """(modelled - published) / published."""
        return (self.modelled - self.figure.published) / self.figure.published

    @property
    def within_tolerance(self) -> bool:
        """A check within its tolerance (a prediction has none: always True)."""
        tol = self.figure.tolerance
        return tol is None or abs(self.rel_error) <= tol


def _peer(peer: str, source: str, model: str, figures: list[dict], **shared) -> tuple:
    """The :class:`PeerFigure` of each of ``figures`` (its own fields) of one ``peer``,
    whose ``source``, ``model`` and ``shared`` fields (scene, overrides, inputs) they
    have in common."""
    return tuple(PeerFigure(peer=peer, source=source, model=model, **{**shared, **f})
                 for f in figures)


PEERS: tuple[PeerFigure, ...] = (
    *_peer("Akashi et al. (this machine)", "akashi", "models/akashi92.yaml",
           overrides=(("rdp.culling", False),),
           inputs="512 x 512 pixels, one pixel per 100 ns memory cycle", figures=[
               dict(quantity="frame_time_s", published=PAPER_FRAME_S, sure="seen",
                    figure_text="25 ms/frame",
                    note="every one of the 512 x 512 pixels dispatched; the paper's 25 ms "
                         "reads 1/4 M as 250,000 (262,144 x 100 ns = 26.2144 ms): the "
                         "difference is that reading, explained, not tolerated"),
               dict(quantity="frame_time_s", published=512 * 512 * 100e-9, sure="derived",
                    tolerance=0.001, figure_text="262,144 x 100 ns = 26.2144 ms",
                    note="262,144 pixels x 100 ns, the paper's arithmetic done exactly")]),
    *_peer("VolumePro 500", "volumepro500", "models/volumepro500.yaml",
           scene="models/scenes/parallel-256.yaml", tolerance=0.02, figures=[
               dict(quantity="frames_per_s", published=30.0, sure="seen",
                    figure_text="256^3 at 30 frames/s",
                    inputs="256^3 voxels, 4 pipelines x 125 MHz (256^3 / 500 M/s = 33.6 ms)",
                    note="256^3, 4 pipelines at 125 MHz, beam order from a 4-module skewed "
                         "memory"),
               dict(quantity="samples_per_s", published=500e6, sure="seen",
                    figure_text="more than 500 million samples/s",
                    inputs="4 pipelines x 125 MHz, one sample per pipeline per clock",
                    note="published as more than 500 M samples/s")]),
    *_peer("Ogata, Pfister et al. (2000)", "ogata", "models/volumepro500.yaml",
           quantity="frames_per_s", published=30.0, sure="seen", tolerance=0.02, figures=[
               dict(overrides=(("volume.n", 512), ("vmu.nodes", 32)),
                    figure_text="30 Hz for 512^3 with 32 pipelines",
                    inputs="512^3 voxels, 32 pipelines at the VolumePro 500's 125 MHz",
                    note="512^3 with 32 pipelines at the VolumePro rate"),
               dict(overrides=(("volume.n", 1024), ("vmu.nodes", 256), ("screen.width", 64),
                               ("screen.height", 64)),
                    figure_text="30 Hz for 1024^3 with 256 pipelines",
                    inputs="1024^3 voxels, 256 pipelines at the VolumePro 500's 125 MHz",
                    note="1024^3 with 256 pipelines at the VolumePro rate (beams: the screen "
                         "does not matter)")]),
    PeerFigure(peer="Cube-4 on Teramac (prototype)", source="cube4-teramac",
               model="models/cube4-teramac.yaml", scene="models/scenes/parallel-128.yaml",
               quantity="frame_time_s", published=0.65, sure="seen", role="prediction",
               figure_text="128^3 in 0.65 s at 0.96 MHz",
               inputs="128^3 voxels, 0.96 MHz clock (and the assumed 4 pipelines)",
               note="128^3 at 0.96 MHz; 4 pipelines assumed (the source's abstract gives no "
                    "pipeline count): the frame time depends on overheads the inputs do not fix"),
    PeerFigure(peer="Cube-3", source="cube3", model="models/cube3.yaml",
               quantity="frames_per_s", published=30.0, sure="derived", tolerance=0.02,
               figure_text="512^3 at about 30 frames/s (target)",
               inputs="512^3 voxels, one 512-voxel beam per 127 ns (derived from the target)",
               note="a design target; its 127 ns per 512-voxel beam is derived from the 30 "
                    "frames/s itself"),
    PeerFigure(peer="VolumePro 1000", source="volumepro1000", model="models/volumepro1000.yaml",
               quantity="frames_per_s", published=round(1e9 / 512 ** 3, 2), sure="derived",
               tolerance=0.02,
               figure_text="10^9 samples/s, so 512^3 at 7.45 frames/s",
               inputs="10^9 samples/s (as 8 x 125 MHz), 512^3 voxels",
               note="10^9 samples/s on 512^3 before space skipping; 8 modules at 125 MHz "
                    "assumed"),
)


def _value(quantity: str, result, cfg, dims) -> float:
    """The quantity of ``result`` (the model's run of ``cfg``, volume ``dims``): the frame
    time (s), frames per second or samples per second (every voxel a sample in beam
    order, n per ray otherwise).  ValueError for an unknown quantity."""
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
    """Model ``fig``'s machine (its model and scene files under ``root``, with its
    overrides) at ``fidelity`` and return the :class:`PeerComparison` with the
    published value."""
    from ...api import simulate
    from ...config import load_machine, load_scene
    cfg = load_machine(root / fig.model, list(fig.overrides))
    scene = load_scene(root / fig.scene) if fig.scene else None
    base = (root / fig.scene).parent if fig.scene else None
    r = simulate(cfg, scene, fidelity=fidelity, source=fig.scene or "(standard view)",
                 base_dir=base)
    dims = tuple(r.extra.get("volume_dims") or (cfg.volume.n,) * 3)
    return PeerComparison(fig, _value(fig.quantity, r, cfg, dims), r.frame_time_s,
                          r.frame_bottleneck, r.fidelity)


def compare_all(root: Path, fidelity: str = "auto") -> list[PeerComparison]:
    """Every figure of :data:`PEERS` against its model (files under ``root``)."""
    return [compare(f, root, fidelity) for f in PEERS]


def _fmt(q: str, v: float) -> str:
    """A value of quantity ``q`` with its unit (ms, M/s, /s)."""
    if q == "frame_time_s":
        return f"{v * 1e3:.4g} ms"
    if q == "samples_per_s":
        return f"{v / 1e6:.4g} M/s"
    return f"{v:.4g} /s"


def _role(f: PeerFigure) -> str:
    """What the figure's role means, with its inputs."""
    if f.role == "check":
        return f"check: the inputs ({f.inputs}) determine it"
    return f"prediction: not determined by the inputs ({f.inputs})"


def table(rows: list[PeerComparison]) -> str:
    """A Markdown table of ``rows``, one per comparison (what docs/variants.md shows)."""
    out = ["| peer | figure | published | source | role | modelled | error | tolerance |",
           "|---|---|---|---|---|---|---|---|"]
    for c in rows:
        f = c.figure
        tol = f"±{f.tolerance:.1%}" if f.tolerance is not None else "none (reported)"
        out.append(f"| {f.label} | {f.quantity} | {_fmt(f.quantity, f.published)} "
                   f"(\"{f.figure_text}\", {f.sure}) | [{f.source}] | {_role(f)} "
                   f"| {_fmt(f.quantity, c.modelled)} | {c.rel_error:+.2%} | {tol} |")
    return "\n".join(out)


def predictions_table(rows: list[PeerComparison]) -> str:
    """A Markdown table: per peer of ``rows``, its out-of-sample figure against the model, or that
    it has none."""
    out = ["| peer | out-of-sample figure | modelled | error |", "|---|---|---|---|"]
    peers = list(dict.fromkeys(c.figure.peer for c in rows))
    for peer in peers:
        preds = [c for c in rows if c.figure.peer == peer and c.figure.role == "prediction"]
        if not preds:
            out.append(f"| {peer} | no out-of-sample figure | | |")
        for c in preds:
            f = c.figure
            out.append(f"| {peer} | {_fmt(f.quantity, f.published)} [{f.source}] "
                       f"| {_fmt(f.quantity, c.modelled)} | {c.rel_error:+.2%} |")
    return "\n".join(out)


def sources_list() -> str:
    """The publications, one Markdown list item per key."""
    return "\n".join(f"- [{k}] {v}." for k, v in SOURCES.items())


if __name__ == "__main__":
    from ...io.shipped import models_dir
    _rows = compare_all(models_dir().parent)
    print(table(_rows) + "\n\n" + predictions_table(_rows) + "\n\n" + sources_list())
