"""The synthetic volumes (``dse.render.synthetic``): each generator follows its parameters."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dse.config.scene import MarschnerLobbParams, SphereParams
from dse.render.synthetic import generate, marschner_lobb_field


def test_sphere_generator_follows_its_parameters():
    v = generate("sphere", (33, 33, 33), SphereParams(radius=10.0, edge_width=2.0))
    assert v[16, 16, 16] == 255 and v[0, 0, 0] == 0
    assert v[16, 16, 16 + 9] == 255 and v[16, 16, 16 + 11] == 0      # edge ramp 9 ... 11
    assert v[16, 16, 26] == 128                                      # r = 10: halfway (127.5)


def test_blobs_are_reproducible_from_their_seed():
    from dse.config.scene import BlobsParams
    a = generate("blobs", (20, 20, 20), BlobsParams(seed=4))
    assert np.array_equal(a, generate("blobs", (20, 20, 20), BlobsParams(seed=4)))
    assert not np.array_equal(a, generate("blobs", (20, 20, 20), BlobsParams(seed=5)))
    assert a.max() == 255


def test_marschner_lobb_samples_the_published_formula():
    v = generate("marschner-lobb", (41, 41, 41), MarschnerLobbParams())
    x = y = z = np.linspace(-1, 1, 41)
    i, j, k = 5, 30, 17
    rho = (1 - math.sin(math.pi * z[k] / 2) + 0.25 * (1 + math.cos(
        2 * math.pi * 6 * math.cos(math.pi * math.hypot(x[i], y[j]) / 2)))) / 2.5
    assert v[i, j, k] == math.floor(255 * rho + 0.5)
    assert marschner_lobb_field(0.0, 0.0, -1.0) == pytest.approx(1.0)
