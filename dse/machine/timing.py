"""Per-unit timing derived from a machine config, in integer picoseconds.

This is the one place where config values (ns, MB/s) become the event model's
time base (integer picoseconds).  Every tier (event, analytic, and later ones)
reads the same :class:`MachineTiming`, so they share rounding exactly.

A unit is described by its *interval* (how long it is busy with one ray: the
least time between two rays entering it) and its *latency* (from a ray
entering it to the ray leaving it).  For an unpipelined unit they are equal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config.machine import MachineConfig

__all__ = ["PS_PER_NS", "ns_to_ps", "UnitTiming", "MachineTiming", "machine_timing",
           "vcp_depth", "UNIT_ORDER"]

PS_PER_NS = 1000
#: The ray pipeline, upstream first.  Ties for the bottleneck go to the earlier unit.
UNIT_ORDER = ("rdp", "pvm", "lut", "vcp", "sp")


def ns_to_ps(ns: float) -> int:
    """Nanoseconds (config) to integer picoseconds (model time base), rounded to nearest."""
    return int(round(ns * PS_PER_NS))


def vcp_depth(leaves: int, arity: int = 2) -> int:
    """Levels of a VCP tree over ``leaves`` inputs: ceil(log_arity(leaves)), 0 for one leaf.

    Computed with integers (no floating-point log) so that exact powers never
    round up.  A leaf count that is not a power of the arity gets the next
    level up: a tree padded with transparent (alpha = 1, K = 0) leaves.
    """
    depth, span = 0, 1
    while span < leaves:
        span *= arity
        depth += 1
    return depth


@dataclass(frozen=True)
class UnitTiming:
    """One unit's time per ray (interval) and time through it (latency), in ps."""
    name: str
    interval_ps: int
    latency_ps: int


@dataclass(frozen=True)
class MachineTiming:
    """Everything the timing tiers need to know about a machine (no geometry, no voxels)."""
    rdp_test_ps: int          # per tested pixel (every pixel, dispatched or culled)
    rdp_setup_ps: int         # per dispatched ray, on top of its test
    pvm_cycles_per_ray: int   # memory cycles per ray in the PVM
    memory_cycle_ps: int
    vcp_levels: int
    units: tuple[UnitTiming, ...]
    fifo_depths: tuple[int, ...]   # between consecutive units of UNIT_ORDER
    load_ps: int              # SCU volume load before the frame (0 when resident)
    culling: bool

    def unit(self, name: str) -> UnitTiming:
        for u in self.units:
            if u.name == name:
                return u
        raise KeyError(name)

    @property
    def latency_ps(self) -> int:
        """Time of one ray through the empty pipeline (its own RDP test and set-up included)."""
        return sum(u.latency_ps for u in self.units)


def machine_timing(cfg: MachineConfig) -> MachineTiming:
    """Derive the per-unit timing of ``cfg`` (see docs/machine-model.md)."""
    n = cfg.volume.n
    nodes = cfg.vmu_nodes
    planes_per_node = math.ceil(n / nodes)
    reads_per_plane = 4 if (cfg.vmu.interpolation == "continuous" and not cfg.vmu.split_banks) else 1
    cycles = planes_per_node * reads_per_plane
    cycle_ps = ns_to_ps(cfg.memory.cycle_ns)
    test_ps = ns_to_ps(cfg.rdp.pixel_test_ns)
    setup_ps = ns_to_ps(cfg.rdp.ray_setup_ns)
    lut_lat = ns_to_ps(cfg.lut.latency_ns)
    lut_ii = ns_to_ps(cfg.lut.latency_ns / cfg.lut.pipeline_stages)
    levels = vcp_depth(nodes, cfg.vcp.arity)
    node_ps = ns_to_ps(cfg.vcp.node_latency_ns)
    node_ii = ns_to_ps(cfg.vcp.node_latency_ns / cfg.vcp.node_pipeline_stages)
    # A tree of zero levels (one node) has nothing to composite: it passes rays through.
    vcp_ii = node_ii if levels else 0
    vcp_lat = levels * node_ps
    sp_ps = ns_to_ps(cfg.sp.pixel_ns)
    units = (
        UnitTiming("rdp", test_ps + setup_ps, test_ps + setup_ps),
        UnitTiming("pvm", cycles * cycle_ps, cycles * cycle_ps),
        UnitTiming("lut", lut_ii, lut_lat),
        UnitTiming("vcp", vcp_ii, vcp_lat),
        UnitTiming("sp", sp_ps, sp_ps),
    )
    load_ps = 0
    if cfg.host.load_volume:
        nbytes = cfg.memory.copies * n ** 3 * cfg.volume.voxel_bytes
        load_ps = int(round(nbytes * 1e6 / cfg.host.link_mb_per_s))  # bytes / (MB/s) in ps
    f = cfg.fifo
    return MachineTiming(rdp_test_ps=test_ps, rdp_setup_ps=setup_ps, pvm_cycles_per_ray=cycles,
                         memory_cycle_ps=cycle_ps, vcp_levels=levels, units=units,
                         fifo_depths=(f.rdp_pvm, f.pvm_lut, f.lut_vcp, f.vcp_sp),
                         load_ps=load_ps, culling=cfg.rdp.culling)
