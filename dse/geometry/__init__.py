"""Camera, pixel rays, the box test and the RDP's principal-axis ray set-up.

The names below are the float64 geometry every tier and the renderer share
(:mod:`.camera`, :mod:`.box`, :mod:`.raysetup`, over the numba loops of :mod:`.compiled`);
:mod:`.rdpfixed` is the RDP's fixed-point set-up, :mod:`.view` a scene as the timing
tiers see it (:func:`dse.geometry.view.resolve_geometry`).
"""

from .box import meets_box, slab_interval
from .camera import Camera, camera_from_config, pixel_rays
from .raysetup import (IN_PLANE_AXES, RaySetup, count_dispatched, dispatch_mask,
                       principal_axis, screen_mask, setup_rays)

__all__ = ["meets_box", "slab_interval", "Camera", "camera_from_config", "pixel_rays",
           "IN_PLANE_AXES", "RaySetup", "count_dispatched", "dispatch_mask", "principal_axis",
           "screen_mask", "setup_rays"]
