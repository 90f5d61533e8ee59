"""The cost rules: memory chips, bank reads, logic devices, energy, power and price.

Pure arithmetic on a machine config and the figures of its parts (docs/cost.md works
every rule by hand):

* :func:`bank_shapes`: the banks ``memory_bytes`` counts, grouped by their shape
  (voxels in one bank): every pipeline, volume buffer, node and copy; a split bank is
  four banks of one coordinate parity each; a skewed memory's module holds the voxels
  (x, y, z) with (x + y + z) mod modules = its index, counted exactly.
* :func:`chips_per_bank`: ceil(voxel bits / width) chips side by side times
  ceil(voxels / words a chip) rows.
* :func:`memory_reads`: the bank reads of one frame.  On the triplicated memory every
  node's banks cycle once a ray in lockstep (the model charges every ray the same
  cycles), so every dispatched ray reads each of the machine's n planes (4 voxels a
  plane for the continuous model, 1 for the discrete); a beam reads each voxel of its
  column once.  The skewed memory's and page-mode DRAM's models count each ray's reads
  (stored voxels in front of the eye, ``RayStream.reads``): the frame's reads are their
  sum.
* :func:`logic_devices`: the largest ratio of a fitted resource to the device's,
  rounded up.
* :func:`frame_energy_j`: reads x chips a read x active power x the part's cycle, plus
  every chip's standby power and every device's typical power over the frame.
"""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np

__all__ = ["bank_shapes", "chips_per_bank", "memory_chips", "reads_per_sample",
           "memory_reads", "shifter_luts", "logic_devices", "frame_energy_j", "RESOURCES"]

#: The FPGA resources a fit gives and a device has.
RESOURCES = ("luts", "ffs", "brams", "dsps")


def _parity_classes(n: int) -> list[int]:
    """Voxels of one n x n plane in each of the four (row, column) parity classes."""
    hi, lo = -(-n // 2), n // 2
    return [c for c in (hi * hi, hi * lo, lo * hi, lo * lo)]


def _skew_modules(n: int, modules: int) -> np.ndarray:
    """Voxels of an n^3 volume in each skewed module: how many (x, y, z) in [0, n)^3
    have (x + y + z) mod ``modules`` equal to the module's index (exact, in O(n))."""
    s = np.arange(2 * n - 1, dtype=np.int64)
    two = np.minimum(np.minimum(s + 1, n), 2 * n - 1 - s)        # pairs x + y = s
    cum = np.concatenate(([0], np.cumsum(two)))
    t = np.arange(3 * n - 2, dtype=np.int64)                        # x + y + z = t
    upper = np.minimum(t, 2 * n - 2) + 1
    lower = np.maximum(t - n + 1, 0)
    three = cum[upper] - cum[lower]
    return np.bincount(t % modules, weights=three, minlength=modules).astype(np.int64)


def bank_shapes(cfg) -> list[tuple[int, int]]:
    """[(banks, voxels in each)] of machine ``cfg``: every bank ``memory_bytes`` counts
    (see the module docstring), grouped by shape, largest shape first."""
    from ..machine.hardware import volume_buffers
    n, nodes, m = cfg.volume.n, cfg.vmu_nodes, cfg.memory
    times = cfg.pvm.count * volume_buffers(cfg)        # as memory_bytes counts them
    shapes: dict[int, int] = {}
    if m.organisation == "skewed":
        counts = _skew_modules(n, nodes).tolist()
        for c in counts:
            for part in ([-(-c // 4)] * 4 if cfg.vmu.split_banks else [c]):
                shapes[part] = shapes.get(part, 0) + times
    else:
        planes = -(-n // nodes)             # a folded node holds ceil(n / nodes) planes
        per_plane = _parity_classes(n) if cfg.vmu.split_banks else [n * n]
        for c in per_plane:
            shapes[planes * c] = shapes.get(planes * c, 0) + times * nodes * m.copies
    return sorted(((k, v) for v, k in shapes.items() if v > 0), key=lambda kv: -kv[1])


def chips_per_bank(voxels: int, voxel_bits: int, width_bits: int, words: int) -> int:
    """Chips of one bank of ``voxels`` voxels of ``voxel_bits`` bits, built of chips of
    ``width_bits`` data pins and ``words`` words: side by side x rows."""
    return -(-voxel_bits // width_bits) * -(-voxels // words)


def memory_chips(shapes: Sequence[tuple[int, int]], voxel_bits: int, width_bits: int,
                 words: int) -> int:
    """Chips of every bank of ``shapes`` (:func:`bank_shapes`)."""
    return sum(count * chips_per_bank(v, voxel_bits, width_bits, words)
               for count, v in shapes)


def reads_per_sample(cfg) -> int:
    """Bank reads of one sample: 4 voxels for the continuous model (split banks read
    them in one cycle, still four reads), 1 for the discrete."""
    return 1 if cfg.vmu.interpolation == "discrete" else 4


def memory_reads(cfg, rays_dispatched: int, dims: Sequence[int],
                 counted: int | None = None) -> int:
    """Bank reads of one frame of ``cfg`` (see the module docstring); ``dims``, the
    scene's volume, sets what beams read (each voxel of the volume once); ``counted``:
    the reads the model counted ray by ray (``RayStream.memory_reads()``), which win
    when given."""
    if counted is not None:
        return int(counted)
    r = reads_per_sample(cfg)
    if cfg.rdp.dispatch == "beams":
        n = cfg.volume.n
        return int(math.prod(min(int(d), n) for d in dims)) * r if rays_dispatched else 0
    return int(rays_dispatched) * cfg.volume.n * r


def shifter_luts(cfg) -> int:
    """LUT4s of a skewed memory's barrel shifters (0 when triplicated): per pipeline a
    log-depth shifter of voxel bits x modules 2:1 multiplexers a stage, one LUT4 each,
    ceil(log2 modules) stages."""
    if cfg.memory.organisation != "skewed":
        return 0
    mods = cfg.vmu_nodes
    stages = (mods - 1).bit_length()
    return cfg.pvm.count * 8 * cfg.volume.voxel_bytes * mods * stages


def logic_devices(needed: Mapping[str, float], device: Mapping[str, float]) -> int:
    """Devices for the ``needed`` resources: ceil of the largest needed / device ratio
    over :data:`RESOURCES` (a resource the device lacks but the logic needs raises
    ValueError naming it)."""
    worst = 0.0
    for r in RESOURCES:
        need = float(needed.get(r, 0))
        if need <= 0:
            continue
        have = float(device[r])
        if have <= 0:
            raise ValueError(f"the logic needs {need:g} {r} and the device has none")
        worst = max(worst, need / have)
    return int(math.ceil(worst - 1e-9)) if worst > 0 else 0


def frame_energy_j(*, reads: int, chips_a_read: int, active_w: float, cycle_s: float,
                   chips: int, standby_w: float, frame_s: float, devices: int = 0,
                   typical_w: float = 0.0) -> float:
    """Energy of one frame: reads x chips_a_read x active_w x cycle_s + chips x
    standby_w x frame_s + devices x typical_w x frame_s."""
    return (reads * chips_a_read * active_w * cycle_s + chips * standby_w * frame_s
            + devices * typical_w * frame_s)
