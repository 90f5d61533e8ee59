"""The result of a render: a linear RGB image, its Z image and what it cost."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["RenderImage"]


@dataclass(frozen=True)
class RenderImage:
    """A rendered frame.

    rgb:  (height, width, 3) float64 linear RGB, black background
    z:    (height, width) float64 depth (distance along the ray from the eye, or from
          the pixel's origin under parallel projection) of the first sample with any
          opacity; ``inf`` where there is none (and for culled rays)
    rays_dispatched: rays that were cast (the RDP's dispatched rays for the machine)
    samples: samples evaluated (machine: plane samples read; reference: ray steps)
    wall_s: wall time of the render, set-up included
    """
    rgb: np.ndarray
    z: np.ndarray
    renderer: str
    rays_dispatched: int
    samples: int
    wall_s: float
    info: dict = field(default_factory=dict)

    @property
    def samples_per_s(self) -> float:
        return self.samples / self.wall_s if self.wall_s > 0 else float("nan")

    @property
    def width(self) -> int:
        return int(self.rgb.shape[1])

    @property
    def height(self) -> int:
        return int(self.rgb.shape[0])
