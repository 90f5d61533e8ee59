"""Synthetic volumes (pure functions of their typed parameters; no file is read).

Every generator returns voxel values as a uint8 array indexed ``[x, y, z]`` whose
voxel (x, y, z) sits at world point (x, y, z).  Real values are rounded to the
nearest integer (halves upward) and clipped to 0 ... 255.

* ``sphere`` (:class:`~dse.config.scene.SphereParams`): value ``inside`` within
  ``radius - edge_width/2`` of ``center``, ``outside`` beyond ``radius + edge_width/2``,
  linear in the distance in between.
* ``blobs`` (:class:`~dse.config.scene.BlobsParams`): the sum of ``count`` isotropic
  Gaussians, centres uniform in the middle 60 % of each edge, sigma uniform in
  [sigma_min, sigma_max] times the smallest edge, weights uniform in [0.5, 1];
  scaled so the field's maximum is ``peak``.  Random draws come from the generator
  passed in (the caller seeds it with ``params.seed``).
* ``marschner-lobb`` (:class:`~dse.config.scene.MarschnerLobbParams`): Marschner and
  Lobb's test signal rho(x, y, z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2 + y^2))))
  / (2 (1 + alpha)), rho_r(r) = cos(2 pi f_M cos(pi r / 2)), sampled on [-1, 1]^3
  (first voxel at -1, last at +1) and scaled by 255.
"""

from __future__ import annotations

import numpy as np

from ..config.scene import BlobsParams, MarschnerLobbParams, SphereParams

__all__ = ["sphere", "blobs", "marschner_lobb", "to_uint8", "GENERATORS", "generate"]


def to_uint8(values: np.ndarray) -> np.ndarray:
    """Real voxel values -> uint8 (nearest integer, halves upward, clipped to 0 ... 255)."""
    return np.clip(np.floor(values + 0.5), 0, 255).astype(np.uint8)


def _grid(dims):
    return np.meshgrid(*(np.arange(d, dtype=np.float64) for d in dims), indexing="ij")


def sphere(dims, p: SphereParams, rng=None) -> np.ndarray:
    """A ball with a linear edge ramp."""
    c = np.asarray(p.center if p.center is not None else [(d - 1) / 2.0 for d in dims])
    radius = p.radius if p.radius is not None else 0.35 * (min(dims) - 1)
    x, y, z = _grid(dims)
    r = np.sqrt((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2)
    w = np.clip((radius - r) / p.edge_width + 0.5, 0.0, 1.0)
    return to_uint8(p.outside + (p.inside - p.outside) * w)


def blobs(dims, p: BlobsParams, rng: np.random.Generator) -> np.ndarray:
    """A sum of Gaussian blobs placed by ``rng``."""
    dims_a = np.asarray(dims, dtype=np.float64)
    edge = float(min(dims) - 1)
    centres = (0.2 + 0.6 * rng.random((p.count, 3))) * (dims_a - 1)
    sigmas = (p.sigma_min + (p.sigma_max - p.sigma_min) * rng.random(p.count)) * edge
    weights = 0.5 + 0.5 * rng.random(p.count)
    axes = [np.arange(d, dtype=np.float64) for d in dims]
    field = np.zeros(tuple(dims), dtype=np.float64)
    for c, s, w in zip(centres, sigmas, weights):
        # Separable: exp(-|x - c|^2 / 2 s^2) is a product of three 1-D factors.
        g = [np.exp(-((a - ci) ** 2) / (2.0 * s * s)) for a, ci in zip(axes, c)]
        field += w * g[0][:, None, None] * g[1][None, :, None] * g[2][None, None, :]
    peak = float(field.max())
    return to_uint8(field * (p.peak / peak)) if peak > 0 else np.zeros(tuple(dims), np.uint8)


def marschner_lobb_field(x, y, z, f_m: float = 6.0, alpha: float = 0.25):
    """Marschner and Lobb's signal rho in [0, 1] at points of [-1, 1]^3."""
    r = np.sqrt(x * x + y * y)
    rho_r = np.cos(2.0 * np.pi * f_m * np.cos(np.pi * r / 2.0))
    return (1.0 - np.sin(np.pi * z / 2.0) + alpha * (1.0 + rho_r)) / (2.0 * (1.0 + alpha))


def marschner_lobb(dims, p: MarschnerLobbParams, rng=None) -> np.ndarray:
    """The Marschner-Lobb signal sampled on the grid, [-1, 1] along each edge."""
    coords = [np.linspace(-1.0, 1.0, d) for d in dims]
    x, y, z = np.meshgrid(*coords, indexing="ij")
    return to_uint8(255.0 * marschner_lobb_field(x, y, z, p.f_m, p.alpha))


#: name -> generator(dims, typed params, rng)
GENERATORS = {"sphere": sphere, "blobs": blobs, "marschner-lobb": marschner_lobb}


def generate(name: str, dims, params, seed: int | None = None) -> np.ndarray:
    """Run generator ``name``; its random generator is seeded from ``params.seed`` (if any)."""
    rng = np.random.default_rng(getattr(params, "seed", 0) if seed is None else seed)
    return np.ascontiguousarray(GENERATORS[name](tuple(int(d) for d in dims), params, rng))
