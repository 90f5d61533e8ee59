"""The machine model file (``models/*.yaml``) as typed, frozen objects.

Units are in the key names.  Defaults are the paper's machine where the paper
gives a value and a documented assumption where it is silent
(``docs/machine-model.md`` lists each with its source).

The sections follow the machine's units along a ray: ``volume`` and ``screen`` (the
problem's size), ``memory`` and ``vmu`` (the parallel volume memory), ``rdp`` (ray
dispatch), ``pvm`` (the pipelines), ``lut``, ``vcp`` (the compositing tree), ``sp``
(the screen processor), ``fifo`` (the queues between them), ``host`` (loading the
volume), ``logic`` (the FPGA the logic is costed on), ``run`` (how many frames) and
``rtl`` (the register-transfer twin's clock).
Times are in ns here and become integer picoseconds in :mod:`dse.machine.timing`.
"""

from __future__ import annotations

from typing import Literal, Optional, Union

from pydantic import Field, model_validator

from .base import Node, Rule

__all__ = ["MachineConfig", "SCHEMA_VERSION"]

#: The machine file format's version; a file with a larger ``schema_version`` is refused.
SCHEMA_VERSION = 1


class VolumeCfg(Node):
    """The volume memory's size: n voxels per edge (n^3 voxels, one byte each)."""
    n: int = Field(512, ge=1, le=1_000_000, description="voxels per edge of the volume memory")
    voxel_bytes: int = Field(1, ge=1, le=8, description="bytes per stored voxel")


class ScreenCfg(Node):
    """The screen: width x height pixels, one ray each."""
    width: int = Field(512, ge=1, le=1_000_000, description="pixels")
    height: int = Field(512, ge=1, le=1_000_000, description="pixels")


class MemoryCfg(Node):
    """The VMU banks' memory technology and organisation.

    Rules between the keys: ``page_dram`` is modelled for the triplicated memory only,
    and its page hit is never slower than a row miss (``page_hit_ns <= cycle_ns``); the
    skewed memory stores one copy (``copies: 1``); with refresh on, one memory cycle
    fits between two refreshes (``refresh_interval_ns >= refresh_ns + cycle_ns``, also
    in whole picoseconds).
    """
    cycle_ns: float = Field(100.0, gt=0, le=1e9,
                            description="time between two accesses of one bank (with "
                                        "kind: page_dram, the random (row-miss) cycle)")
    access_ns: Optional[float] = Field(
        None, gt=0, le=1e9, description="address to data of one access; null = cycle_ns")
    kind: Literal["sram", "page_dram"] = Field(
        "sram", description="sram: every access one cycle_ns; page_dram: fast-page-mode "
                            "DRAM, an access in the bank's open row takes page_hit_ns, "
                            "another cycle_ns (the random cycle)")
    row_voxels: int = Field(512, ge=1, le=1 << 30,
                            description="page_dram: voxels per DRAM row of a node's bank, "
                                        "in the bank's address order")
    page_hit_ns: float = Field(55.0, gt=0, le=1e9,
                               description="page_dram: fast-page-mode cycle (an access in "
                                           "the open row)")
    organisation: Literal["triplicated", "skewed"] = Field(
        "triplicated", description="triplicated: node i holds the planes x=i, y=i, z=i "
                                   "(conflict-free for every ray); skewed: one copy, voxel "
                                   "(x, y, z) in module (x + y + z) mod nodes (a ray costs "
                                   "the accesses of its busiest module)")
    copies: int = Field(3, ge=1, le=3,
                        description="stored copies of the volume (3 = X, Y and Z banks)")
    refresh_interval_ns: float = Field(
        0.0, ge=0, le=1e12, description="time between DRAM refresh requests; 0 = no refresh")
    refresh_ns: float = Field(0.0, ge=0, le=1e9,
                              description="time the banks are busy for one refresh; 0 = off")
    part: Optional[str] = Field(
        None, min_length=1, max_length=4096,
        description="the memory chip the banks are built of: a shipped part's name "
                    "(models/parts/NAME.yaml) or a path to a part file (relative to the "
                    "machine file); null = not costed (docs/cost.md)")

    @model_validator(mode="after")
    def _refresh(self) -> "MemoryCfg":
        """The rules between the keys (see the class docstring); raises :class:`Rule`."""
        if self.kind == "page_dram" and self.organisation == "skewed":
            raise Rule("kind", self.kind, "page_dram is modelled for the triplicated memory "
                       "only; set memory.organisation: triplicated")
        if self.kind == "page_dram" and self.page_hit_ns > self.cycle_ns:
            raise Rule("page_hit_ns", self.page_hit_ns,
                       f"must be <= cycle_ns = {self.cycle_ns:g} (a page hit is never slower "
                       "than a row miss)")
        if self.organisation == "skewed" and self.copies != 1:
            raise Rule("copies", self.copies, "must be 1 with memory.organisation: skewed "
                       "(the skewed memory stores the volume once); set memory.copies: 1")
        # Compared in whole picoseconds too, as the model counts time (docs/conventions.md).
        ps = [int(round(v * 1000)) for v in (self.refresh_interval_ns, self.refresh_ns,
                                            self.cycle_ns)]
        if self.refresh_ns > 0 and (self.refresh_interval_ns < self.refresh_ns + self.cycle_ns
                                    or ps[0] < ps[1] + max(ps[2], 1)):
            raise Rule("refresh_interval_ns", self.refresh_interval_ns,
                       f"must be >= refresh_ns + cycle_ns = {self.refresh_ns + self.cycle_ns:g} "
                       "when refresh_ns > 0 (the banks must fit one memory cycle between "
                       "refreshes); set refresh_ns: 0 to turn refresh off")
        return self


class VmuCfg(Node):
    """The VMU nodes of the parallel volume memory."""
    nodes: Optional[int] = Field(None, ge=1, description="VMU nodes; default volume.n")
    interpolation: Literal["discrete", "continuous", "bilinear_literal"] = Field(
        "discrete", description="discrete: the voxel a sample falls in; continuous: bilinear "
                                "of the 4 voxels on the plane; bilinear_literal: the paper's "
                                "printed weights (extra -2xy in the first), timed as continuous")
    split_banks: bool = Field(
        False, description="banks split by coordinate parity: the 4 reads of the "
                           "continuous model in one cycle")


class RdpCfg(Node):
    """The ray dispatch processor: which rays it sends, in which order, at what cost.

    Per frame it tests pixels (or finds span ends) against the volume's box when
    ``culling`` is on, sets up each dispatched ray (``ray_setup_ns``) and deals the
    rays to the pipelines in scan ``order``.
    """
    count: int = Field(1, ge=1, le=1024,
                       description="RDPs: 1 (one RDP deals the rays to the pvm.count "
                                   "pipelines in turn) or pvm.count (one per pipeline, "
                                   "pixels interleaved among them)")
    dispatch: Literal["pixels", "beams"] = Field(
        "pixels", description="pixels: one ray per screen pixel (image order, the paper); "
                              "beams: one beam per voxel column of the volume along the "
                              "view's principal axis, every voxel read once (object order, "
                              "Cube-4 and VolumePro)")
    culling: bool = True
    cull_mode: Literal["spans", "pixels"] = Field(
        "spans", description="spans: per scanline segment, the first and last pixel whose "
                             "ray meets the box (span_setup_ns), the rest never visited; "
                             "pixels: every pixel's ray tested (pixel_test_ns)")
    pixel_test_ns: float = Field(50.0, ge=0, le=1e9,
                                 description="cull_mode pixels: time to test one pixel's "
                                             "ray against the box")
    span_setup_ns: float = Field(100.0, ge=0, le=1e9,
                                 description="cull_mode spans: time to find one scanline "
                                             "segment's first and last dispatched pixel")
    ray_setup_ns: float = Field(50.0, ge=0, le=1e9,
                                description="time to set up and send one dispatched ray")
    order: Literal["scanline", "tiles"] = Field(
        "scanline", description="scan order: scanline (rows top to bottom, each left to "
                                "right) or tiles (tile_px square tiles row by row, scanline "
                                "order inside a tile)")
    tile_px: int = Field(16, ge=1, le=1_000_000, description="tile edge in pixels "
                                                             "(order: tiles)")
    setup_bits: Optional[int] = Field(
        None, ge=4, le=24, description="fraction bits of the fixed-point ray set-up "
                                       "(dse/geometry/rdpfixed.py, docs/rtl.md); null = float64")


class PvmCfg(Node):
    """The ray pipelines: PVM (with its own copy of the volume), LUT and VCP tree."""
    count: int = Field(1, ge=1, le=1024,
                       description="ray pipelines; each has its own volume memory, LUTs "
                                   "and VCP tree, and the SP stores their pixels in order")


class LutCfg(Node):
    """The c/alpha lookup tables (one per voxel stream, all in parallel).

    ``delta_d_levels`` is an integer in 1 ... 4096 or ``"exact"``.
    """
    latency_ns: float = Field(35.0, ge=0, le=1e9, description="one table look-up")
    pipeline_stages: int = Field(1, ge=1, le=1024,
                                 description="internal stages; a new ray every latency/stages")
    delta_d_levels: Union[int, str] = Field(
        "exact", description="step-length corrected tables: an integer >= 1 (Delta-d "
                             "quantised to that many levels in [1, sqrt 3]) or \"exact\"")
    output_bits: Optional[int] = Field(
        None, ge=2, le=24, description="bits of each LUT output (K and alpha'); null = float64")

    @model_validator(mode="after")
    def _levels(self) -> "LutCfg":
        """``delta_d_levels`` is ``"exact"`` or an integer in 1 ... 4096."""
        v = self.delta_d_levels
        if isinstance(v, str) and v != "exact" or isinstance(v, int) and not 1 <= v <= 4096:
            raise Rule("delta_d_levels", v, 'must be an integer in 1 ... 4096 or "exact"')
        return self


class VcpCfg(Node):
    """The tree of voxel content processors: ``arity`` children per node, a tree over the
    VMU nodes (padded to a full tree of ``arity ** depth`` leaves), each node compositing
    near over far in ``node_latency_ns``."""
    arity: int = Field(2, ge=2, le=64, description="children per VCP node")
    node_latency_ns: float = Field(80.0, gt=0, le=1e9, description="one VCP node operation")
    node_pipeline_stages: int = Field(1, ge=1, le=1024,
                                      description="internal stages of a node; 1 = not pipelined")
    datapath_bits: Optional[int] = Field(
        None, ge=2, le=24, description="bits of K and alpha in the VCP nodes; null = float64")


class SpCfg(Node):
    """The screen processor."""
    pixel_ns: float = Field(50.0, ge=0, le=1e9, description="time to store one pixel and its Z")
    frame_filter_ns: float = Field(
        0.0, ge=0, le=1e12, description="per-frame filter (e.g. histogram equalisation) after "
                                        "the frame's last pixel; 0 = none")
    double_buffer: bool = Field(
        False, description="two screen memories: the next frame's pixels are stored while "
                           "the last frame is filtered")


class FifoCfg(Node):
    """Depths (in rays) of the FIFOs between units."""
    rdp_pvm: int = Field(4, ge=1, le=1_000_000)
    pvm_lut: int = Field(4, ge=1, le=1_000_000)
    lut_vcp: int = Field(4, ge=1, le=1_000_000)
    vcp_sp: int = Field(4, ge=1, le=1_000_000)


class HostCfg(Node):
    """The host link through which the SCU loads the volume."""
    link_mb_per_s: float = Field(10.0, gt=0, le=1e9, description="MB/s (10^6 bytes per second)")
    load_volume: bool = Field(False, description="load the volume before the frame "
                                                 "(false: the volume is already resident)")
    reload_per_frame: bool = Field(False, description="load a new volume before every frame "
                                                      "(a time-varying data set)")
    broadcast: bool = Field(False, description="send one copy that every bank stores at once, "
                                               "instead of memory.copies copies")
    overlap: bool = Field(False, description="load the next frame's volume while the current "
                                             "frame renders (a second volume buffer)")


class LogicCfg(Node):
    """The device the machine's logic (RDP, PVM control, LUTs, VCP tree, SP, FIFOs) is
    costed on: an FPGA part, fitted with the register-transfer twin's resources."""
    part: Optional[str] = Field(
        None, min_length=1, max_length=4096,
        description="an FPGA part: a shipped part's name or a path to a part file "
                    "(relative to the machine file); null = logic not costed")


class RunCfg(Node):
    """What one simulation covers: ``frames`` frames back to back (more than one gives the
    steady-state period as the frame time)."""
    frames: int = Field(1, ge=1, le=1000,
                        description="frames rendered back to back; with more than one, the "
                                    "frame time is the steady-state period")


class RtlCfg(Node):
    """The register-transfer twin (``dse rtl``, docs/rtl.md): its clock and a choice of its
    structure the frame does not see.  The event model ignores this section."""
    clock_ns: Optional[float] = Field(
        None, gt=0, le=1e6, description="the twin's clock period; every unit time must be a "
                                        "whole number of clocks (null: not set, dse rtl "
                                        "refuses to run)")
    retimed: bool = Field(
        False, description="the twin built for its clock: the RDP's box-test cross products "
                           "in a register stage of their own, a two-entry buffer between the "
                           "RDP's test pipeline and its sequencer, and a constant ready from "
                           "every unit that provably takes an item every clock (the SP at one "
                           "clock a pixel, the LUT and the unfolded VCP at one clock a pass); "
                           "the frame, the image and the counters are unchanged, the start-up "
                           "(outside the frame) 2 clocks longer a pass of the RDP's pipeline "
                           "(docs/rtl.md, 'Retimed')")


class MachineConfig(Node):
    """A whole machine model: the sections below, each with its own rules.

    Rules across sections: ``vmu.nodes <= volume.n`` (a node serves at least one
    plane); ``memory.kind: page_dram`` needs pixel dispatch on single-ported banks
    (``rdp.dispatch: pixels``, ``vmu.split_banks: false``); ``rdp.count`` is 1 or
    ``pvm.count``.  :attr:`access_ns` and :attr:`vmu_nodes` resolve the defaults that
    depend on other keys.
    """
    schema_version: int = Field(SCHEMA_VERSION, ge=1, le=SCHEMA_VERSION)
    name: str = "machine"
    description: str = ""
    volume: VolumeCfg = VolumeCfg()
    screen: ScreenCfg = ScreenCfg()
    memory: MemoryCfg = MemoryCfg()
    vmu: VmuCfg = VmuCfg()
    pvm: PvmCfg = PvmCfg()
    rdp: RdpCfg = RdpCfg()
    lut: LutCfg = LutCfg()
    vcp: VcpCfg = VcpCfg()
    sp: SpCfg = SpCfg()
    fifo: FifoCfg = FifoCfg()
    host: HostCfg = HostCfg()
    logic: LogicCfg = LogicCfg()
    run: RunCfg = RunCfg()
    rtl: RtlCfg = RtlCfg()

    @model_validator(mode="after")
    def _nodes_fit(self) -> "MachineConfig":
        """The rules across sections (see the class docstring); raises :class:`Rule`."""
        if self.vmu.nodes is not None and self.vmu.nodes > self.volume.n:
            raise Rule("vmu.nodes", self.vmu.nodes,
                       f"must be <= volume.n = {self.volume.n} (a VMU node serves at "
                       "least one plane)")
        if self.memory.kind == "page_dram" and (self.rdp.dispatch != "pixels"
                                                or self.vmu.split_banks):
            raise Rule("memory.kind", self.memory.kind,
                       "page_dram is modelled for pixel dispatch on single-ported banks; "
                       "set rdp.dispatch: pixels and vmu.split_banks: false")
        if self.rdp.count not in (1, self.pvm.count):
            raise Rule("rdp.count", self.rdp.count,
                       f"must be 1 or pvm.count = {self.pvm.count} (one RDP for all the "
                       "pipelines, or one per pipeline)")
        return self

    @property
    def access_ns(self) -> float:
        """Memory access time, resolved (``memory.access_ns`` or ``memory.cycle_ns``)."""
        m = self.memory
        return m.access_ns if m.access_ns is not None else m.cycle_ns

    @property
    def vmu_nodes(self) -> int:
        """VMU nodes, resolved (``vmu.nodes`` or ``volume.n``)."""
        return self.vmu.nodes if self.vmu.nodes is not None else self.volume.n
