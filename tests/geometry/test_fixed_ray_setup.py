"""The fixed-point RDP set-up (``dse.geometry.rdpfixed``) by hand, and its box test against
the float64 one."""

from __future__ import annotations

import numpy as np

from dse.geometry.camera import Camera
from dse.geometry.raysetup import screen_mask
from dse.geometry.rdpfixed import fixed_camera, fixed_mask, fixed_setup


def test_fixed_setup_by_hand_axis_parallel_view():
    # Parallel view along -x from x = 10 through the middle of a 4^3 volume: every ray has
    # principal axis x, sign -1, zero steps; with F = 4 the 2 x 2 screen's pixel (0, 0)
    # is half a pixel (scale 2: one voxel) off the middle on each in-plane axis.
    cam = Camera.look(np.array([10.0, 1.5, 1.5]), np.array([1.5, 1.5, 1.5]), (0, 0, 1), 30.0,
                      "parallel", 2.0)
    fc = fixed_camera(cam, 2, 2, 4)
    fr = fixed_setup(fc, (4, 4, 4))
    assert fr.axis.tolist() == [0, 0, 0, 0] and fr.sign.tolist() == [-1] * 4
    assert fr.step.tolist() == [[0, 0]] * 4
    # r = f x up = (0, 1, 0), u = z.  Pixel (0, 0): sx = -1/2, sy = +1/2, so
    # y = 1.5 - 0.5 * 2 = 0.5 (8 sixteenths) and z = 1.5 + 0.5 * 2 = 2.5 (40); pixel (1, 1)
    # the other way round.
    assert fr.entry[0].tolist() == [8, 40] and fr.entry[3].tolist() == [40, 8]
    assert fr.hit.all()
    assert fr.level(4).tolist() == [0, 0, 0, 0]       # Delta-d = 1: the first table


def test_fixed_mask_agrees_with_the_float_box_test_but_for_grazing_rays():
    cam = Camera.look(np.array([60.0, -40.0, 30.0]), np.array([15.5, 15.5, 15.5]),
                      (0, 0, 1), 30.0)
    a = screen_mask(cam, 48, 40, (32, 32, 32))
    b = fixed_mask(cam, 48, 40, (32, 32, 32), 16)
    assert a.sum() > 500 and (a != b).sum() <= 2
