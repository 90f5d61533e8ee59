"""Per-unit timing derived from a machine config, in integer picoseconds.

This is the one place where config values (ns, MB/s) become the event model's
time base (integer picoseconds).  Every tier (event, analytic, and later ones)
reads the same :class:`MachineTiming`, so they share rounding exactly.

A unit is described by its *interval* (how long it is busy with one ray: the
least time between two rays entering it) and its *latency* (from a ray
entering it to the ray leaving it).  For an unpipelined unit they are equal.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..config.machine import MachineConfig
from .hardware import hardware_cost, memory_bytes
from .tree import passes, vcp_depth

__all__ = ["PS_PER_NS", "ns_to_ps", "UnitTiming", "MachineTiming", "machine_timing",
           "with_passes", "with_pvm_cycles", "pvm_unit", "vcp_depth", "stage_capacity", "UNIT_ORDER", "reads_per_plane", "span_segments",
           "pvm_capacity"]

PS_PER_NS = 1000
#: The ray pipeline, upstream first.  Ties for the bottleneck go to the earlier unit.
UNIT_ORDER = ("rdp", "pvm", "lut", "vcp", "sp")


def ns_to_ps(ns: float) -> int:
    """Nanoseconds (config) to integer picoseconds (model time base), rounded to nearest."""
    return int(round(ns * PS_PER_NS))


@dataclass(frozen=True)
class UnitTiming:
    """One unit's time per ray (interval) and time through it (latency), in ps.

    capacity: the most rays inside the unit at once (in service or in its
    delay line), ceil(latency / interval); 1 for an unpipelined unit.  With
    this capacity a unit that is never blocked downstream is never held up by
    its own fullness (capacity * interval >= latency).
    """
    name: str
    interval_ps: int
    latency_ps: int
    capacity: int = 1


@dataclass(frozen=True)
class MachineTiming:
    """Everything the timing tiers need to know about a machine (no geometry, no voxels)."""
    rdp_test_ps: int          # per tested pixel (cull_mode pixels with culling; else 0)
    rdp_setup_ps: int         # per dispatched ray, on top of its test
    pvm_cycles_per_ray: int   # memory cycles per ray in the PVM
    memory_cycle_ps: int
    vcp_levels: int           # levels of one VCP tree (without the pass accumulator)
    units: tuple[UnitTiming, ...]
    fifo_depths: tuple[int, ...]   # between consecutive units of UNIT_ORDER
    load_ps: int              # SCU volume load before the first frame (0 when resident)
    culling: bool
    refresh_interval_ps: int = 0   # DRAM refresh request period (0 = no refresh)
    refresh_ps: int = 0            # banks busy per refresh
    filter_ps: int = 0             # SP per-frame filter after the frame's last pixel
    double_buffer: bool = False    # SP: two screen memories
    reload_ps: int = 0             # SCU volume load before every later frame (0 = static volume)
    overlap: bool = False          # the next frame's load may run while this frame renders
    frames: int = 1                # frames simulated back to back
    #: How long before ``refresh_interval_ps`` the first refresh is requested (0 <= phase <
    #: interval; refresh k at k * interval - phase).  Not a config key: the sampled tier
    #: sets it to place refreshes at random in its short runs.
    refresh_phase_ps: int = 0
    lanes: int = 1                 # ray pipelines (pvm.count): PVM, LUT and VCP each
    rdps: int = 1                  # RDPs: 1, or one per lane
    #: True when a ray's PVM cycles depend on the ray (the skewed memory): the ray
    #: stream must carry them (``RayStream.pvm_cycles``); pvm_cycles_per_ray is then
    #: what an axis-parallel ray costs.
    per_ray_pvm: bool = False
    memory_bytes: int = 0          # volume memory, every copy and buffer (dse.machine.hardware)
    #: Part counts (name, count) of dse.machine.hardware.hardware_cost.
    cost: tuple = ()
    #: Passes per ray of a folded VMU: ceil(n / vmu.nodes) (1 when every plane has a node).
    passes: int = 1
    #: RDP time per scanline segment (cull_mode spans with culling; 0 otherwise).  The
    #: segments come with the ray stream (``RayStream.span_starts``).
    rdp_span_ps: int = 0
    #: Scanline segments per frame the RDP sets up (spans with culling; 0 otherwise):
    #: screen.height in scanline order, height x ceil(width / tile_px) in tiles.
    span_segments: int = 0
    #: Memory address-to-data time (memory.access_ns; = memory_cycle_ps by default).
    #: A ray leaves the PVM access - cycle after its last read's cycle slot ends.
    memory_access_ps: int | None = None
    #: What one pass costs the LUT and the VCP, for ``with_passes``: (LUT interval, LUT
    #: latency, LUT stages, VCP node interval, VCP node latency, VCP node stages), ps.
    pass_params: tuple = ()

    @property
    def pvm_offset_ps(self) -> int:
        """access - cycle: when a ray's data is out, relative to the end of its reads."""
        a = self.memory_cycle_ps if self.memory_access_ps is None else self.memory_access_ps
        return a - self.memory_cycle_ps

    @property
    def cost_dict(self) -> dict[str, int]:
        """The part counts as a dict."""
        return dict(self.cost)

    def instances(self, name: str) -> int:
        """How many copies of unit ``name`` the machine has (lanes, RDPs)."""
        if name == "rdp":
            return self.rdps
        if name in ("pvm", "lut", "vcp"):
            return self.lanes
        return 1

    @property
    def refresh_on(self) -> bool:
        """True when DRAM refresh takes bank time."""
        return self.refresh_ps > 0 and self.refresh_interval_ps > 0

    def unit(self, name: str) -> UnitTiming:
        """The UnitTiming of the unit ``name`` (rdp, pvm, lut, vcp, sp); KeyError else."""
        for u in self.units:
            if u.name == name:
                return u
        raise KeyError(name)

    @property
    def latency_ps(self) -> int:
        """Time of one ray through the empty pipeline (its own RDP test and set-up included)."""
        return sum(u.latency_ps for u in self.units)


def reads_per_plane(cfg: MachineConfig) -> int:
    """Memory reads per plane and ray: 4 for the continuous model on single-ported
    banks, 1 for the discrete model, with split banks, or in beam order (every voxel
    is read once; the pipelines interpolate from the beams they hold)."""
    if cfg.rdp.dispatch == "beams":
        return 1
    return 4 if (cfg.vmu.interpolation != "discrete" and not cfg.vmu.split_banks) else 1


def machine_timing(cfg: MachineConfig) -> MachineTiming:
    """Derive the per-unit timing of ``cfg`` (see docs/machine-model.md)."""
    n = cfg.volume.n
    nodes = cfg.vmu_nodes
    # A folded VMU (nodes < n) reads a ray in `p` passes of `nodes` planes each; every
    # unit behind the memory pays per pass too (docs/machine-model.md, "Folded nodes").
    p = passes(n, nodes)
    cycles = p * reads_per_plane(cfg)
    cycle_ps = ns_to_ps(cfg.memory.cycle_ns)
    r = cfg.rdp
    # Without culling nothing is tested; with it, a pixel test per pixel (pixels) or a
    # span set-up per scanline segment (spans) (docs/machine-model.md, "The RDP's culling").
    test_ps = ns_to_ps(r.pixel_test_ns) if (r.culling and r.cull_mode == "pixels") else 0
    span_ps = ns_to_ps(r.span_setup_ns) if (r.culling and r.cull_mode == "spans") else 0
    setup_ps = ns_to_ps(r.ray_setup_ns)
    access_ps = ns_to_ps(cfg.access_ns)
    levels = vcp_depth(nodes, cfg.vcp.arity)
    pass_params = (ns_to_ps(cfg.lut.latency_ns / cfg.lut.pipeline_stages),
                   ns_to_ps(cfg.lut.latency_ns), cfg.lut.pipeline_stages,
                   ns_to_ps(cfg.vcp.node_latency_ns / cfg.vcp.node_pipeline_stages),
                   ns_to_ps(cfg.vcp.node_latency_ns), cfg.vcp.node_pipeline_stages)
    lut, vcp = _pass_units(p, levels, pass_params)
    sp_ps = ns_to_ps(cfg.sp.pixel_ns)
    units = (
        UnitTiming("rdp", test_ps + setup_ps, test_ps + setup_ps),
        pvm_unit(cycles, cycle_ps, access_ps - cycle_ps),   # data out access - cycle late
        lut,
        vcp,
        UnitTiming("sp", sp_ps, sp_ps),
    )
    h = cfg.host
    # One broadcast copy is stored by every bank (of every pipeline) at once; otherwise
    # each copy is sent, to each pipeline's volume memory.
    copies = 1 if h.broadcast else cfg.memory.copies * cfg.pvm.count
    volume_ps = int(round(copies * n ** 3 * cfg.volume.voxel_bytes * 1e6 / h.link_mb_per_s))
    load_ps = volume_ps if (h.load_volume or h.reload_per_frame) else 0
    m = cfg.memory
    f = cfg.fifo
    cost = hardware_cost(cfg)
    return MachineTiming(rdp_test_ps=test_ps, rdp_setup_ps=setup_ps, pvm_cycles_per_ray=cycles,
                         memory_cycle_ps=cycle_ps, vcp_levels=levels, units=units,
                         fifo_depths=(f.rdp_pvm, f.pvm_lut, f.lut_vcp, f.vcp_sp),
                         load_ps=load_ps, culling=cfg.rdp.culling,
                         refresh_interval_ps=ns_to_ps(m.refresh_interval_ns),
                         refresh_ps=ns_to_ps(m.refresh_ns),
                         filter_ps=ns_to_ps(cfg.sp.frame_filter_ns),
                         double_buffer=cfg.sp.double_buffer,
                         reload_ps=volume_ps if h.reload_per_frame else 0,
                         overlap=h.overlap, frames=cfg.run.frames,
                         lanes=cfg.pvm.count, rdps=cfg.rdp.count,
                         per_ray_pvm=(cfg.memory.organisation == "skewed"
                                      or cfg.memory.kind == "page_dram"),
                         memory_bytes=memory_bytes(cfg), cost=tuple(cost.items()),
                         passes=p, rdp_span_ps=span_ps, memory_access_ps=access_ps,
                         span_segments=span_segments(cfg) if span_ps else 0,
                         pass_params=pass_params)


def _pass_units(p: int, levels: int, pass_params: tuple) -> tuple[UnitTiming, UnitTiming]:
    """The LUT's and the VCP's UnitTiming for rays of ``p`` passes."""
    lut_ii1, lut_lat1, lut_stages, node_ii, node_ps, node_stages = pass_params
    # The LUT looks up a pass every lut_ii1: the ray's last pass enters (p - 1) lut_ii1
    # after its first and leaves one look-up later.
    lut_ii = p * lut_ii1
    lut_lat = (p - 1) * lut_ii1 + lut_lat1
    # The tree composites each pass; with p > 1 one more node (the pass accumulator,
    # after the root) composites the passes' results front to back.  A tree of zero
    # levels (one node) with one pass has nothing to composite: it passes rays through.
    acc = 1 if p > 1 else 0
    vcp_ii = p * node_ii if (levels + acc) else 0
    vcp_lat = ((p - 1) * node_ii + (levels + acc) * node_ps) if (levels + acc) else 0
    return (UnitTiming("lut", lut_ii, lut_lat, stage_capacity(lut_ii, lut_lat, lut_stages)),
            UnitTiming("vcp", vcp_ii, vcp_lat, stage_capacity(
                vcp_ii, vcp_lat, (levels + acc) * node_stages)))


def pvm_unit(cycles: int, cycle_ps: int, offset_ps: int) -> UnitTiming:
    """The PVM's UnitTiming for rays of ``cycles`` memory cycles: the data of a ray's last
    read arrives ``offset_ps`` (access - cycle) after its cycle slot ends."""
    ii = cycles * cycle_ps
    lat = max(0, ii + offset_ps)
    return UnitTiming("pvm", ii, lat, pvm_capacity(ii, lat))


def _with_units(timing: MachineTiming, *new: UnitTiming, **fields) -> MachineTiming:
    by_name = {u.name: u for u in new}
    return replace(timing, units=tuple(by_name.get(u.name, u) for u in timing.units),
                   **fields)


def with_pvm_cycles(timing: MachineTiming, cycles: int) -> MachineTiming:
    """``timing`` with every ray taking ``cycles`` memory cycles in the PVM."""
    return _with_units(timing, pvm_unit(cycles, timing.memory_cycle_ps, timing.pvm_offset_ps),
                       pvm_cycles_per_ray=cycles)


def with_passes(timing: MachineTiming, p: int) -> MachineTiming:
    """``timing`` for rays of ``p`` passes instead of the machine's ``timing.passes``: the
    PVM's cycles (reads per plane kept), the LUT and the VCP.  Beams of a volume shorter
    than the machine's n make fewer passes (``RayStream.passes``, dse.machine.dispatch)."""
    if p == timing.passes or not timing.pass_params:
        return timing
    reads = timing.pvm_cycles_per_ray // timing.passes
    return _with_units(with_pvm_cycles(timing, p * reads),
                       *_pass_units(p, timing.vcp_levels, timing.pass_params), passes=p)


def span_segments(cfg: MachineConfig) -> int:
    """Scanline segments per frame: a row per tile column it crosses (docs/machine-model.md)."""
    w, h = cfg.screen.width, cfg.screen.height
    if cfg.rdp.order == "tiles":
        return h * -(-w // cfg.rdp.tile_px)
    return h


def pvm_capacity(interval_ps: int, latency_ps: int) -> int:
    """Rays the PVM holds: 1, plus those whose data is still on its way when the access
    time exceeds the cycle (the banks take the next ray's addresses meanwhile)."""
    if latency_ps <= interval_ps or interval_ps == 0:
        return 1
    return -(-latency_ps // interval_ps)


def stage_capacity(interval_ps: int, latency_ps: int, stages: int) -> int:
    """Rays a pipelined unit holds at once: ceil(latency / interval).

    Rounding the interval to whole picoseconds can make latency / interval a
    little more than the number of physical stages; rounding up keeps
    capacity * interval >= latency, so fullness never slows an unblocked unit.
    A unit with a zero interval but a latency holds one ray per physical stage.
    """
    if latency_ps <= interval_ps:
        return 1
    if interval_ps == 0:
        return max(1, stages)
    return -(-latency_ps // interval_ps)
