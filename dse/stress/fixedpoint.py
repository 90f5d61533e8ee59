"""Fixed-point compositing error: the derived bound and the measured error (docs/stress.md).

Each VCP operation (near (K1, a1) over far (K2, a2) -> (K1 + a1 K2, a1 a2)) rounds both
results to a b-bit word, an error of at most u / 2, u = 1 / (2^b - 1).  Against the exact
composite of the same leaf words, a node over l + r real samples has (K error) + (alpha
error) E <= E_l + E_r + u + (r u)(l - 1) u / 2, whose solution is

    B(m, b) = (m - 1) u (1 + m u)        (m = samples on the ray, m <= n),

the same for the tree (any shape, any arity, padded with exact transparent identities)
and the sequential order (a left-deep tree); two orders differ by at most 2 B.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fixed_point_bound", "fixed_point_errors"]


def fixed_point_bound(m: int, bits: int) -> float:
    """B(m, b): the worst-case |K - K_exact| + |alpha - alpha_exact| of ``m`` samples
    composited in ``bits``-bit words (0 for one sample)."""
    u = 1.0 / ((1 << int(bits)) - 1)
    return max(0, int(m) - 1) * u * (1.0 + int(m) * u)


def _setup(n: int, seed: int):
    """A random rod volume n x 6 x 6 (voxel values 40 ... 255) and a parallel
    camera looking along it: every ray meets about n planes of real samples."""
    from ..config.scene import SceneConfig
    from ..render.volumes import Volume

    rng = np.random.default_rng(seed)
    # A rod n voxels long seen nearly along its length: every ray meets about n planes
    # of real samples, so the whole depth of the tree composites non-trivial values.
    data = rng.integers(40, 256, (n, 6, 6)).astype(np.uint8) if n >= 2 else None
    vol = Volume(data=data)
    scene = SceneConfig.model_validate({
        "camera": {"eye": [-3.0 * n - 10, 2.6, 2.4], "look_at": [(n - 1) / 2, 2.5, 2.5],
                   "up": [0, 0, 1], "projection": "parallel", "parallel_scale": 2.4,
                   "fov_deg": 30},
        "volume": {"dims": [n, 6, 6]},
        "transfer": {"color": [[0, 0, 0, 0], [128, 0.9, 0.5, 0.2], [255, 1, 1, 1]],
                     "opacity": [[0, 0.0], [255, min(0.5, 8.0 / n)]]}}, strict=False)
    return vol, scene


def fixed_point_errors(n: int, bits: int, w: int = 10, h: int = 8, arity: int = 2,
                       seed: int = 0) -> dict:
    """Measured max pixel error of the ``bits``-bit VCP, in tree and sequential order,
    against exact (float64) compositing of the same LUT words, on a rod ``n`` voxels long
    (screen ``w`` x ``h``, VCP ``arity``, volume from ``seed``).  A dict of n, bits,
    arity, tree depth, rays, samples per ray, the three errors, the bound and whether
    both images are finite."""
    from ..config import load_machine
    from ..machine.timing import vcp_depth
    from ..render.emulator import MachineEmulator

    vol, scene = _setup(n, seed)
    base = [("volume.n", n), ("vmu.nodes", n), ("screen.width", w), ("screen.height", h),
            ("vcp.arity", arity), ("lut.output_bits", bits)]
    exact_cfg = load_machine(None, base)
    fixed_cfg = load_machine(None, base + [("vcp.datapath_bits", bits)])
    exact = MachineEmulator(exact_cfg, scene, vol, composite="sequential").render()
    tree = MachineEmulator(fixed_cfg, scene, vol, composite="tree").render()
    seq = MachineEmulator(fixed_cfg, scene, vol, composite="sequential").render()
    rays = exact.rays_dispatched
    return {"n": n, "bits": bits, "arity": arity, "depth": vcp_depth(n, arity), "rays": rays,
            "max_samples": int(round(exact.samples / max(rays, 1))),
            "tree_vs_exact": float(np.max(np.abs(tree.rgb - exact.rgb))),
            "sequential_vs_exact": float(np.max(np.abs(seq.rgb - exact.rgb))),
            "tree_vs_sequential": float(np.max(np.abs(tree.rgb - seq.rgb))),
            "bound": fixed_point_bound(n, bits),
            "finite": bool(np.all(np.isfinite(tree.rgb)) and np.all(np.isfinite(seq.rgb)))}
