"""The integers the twin's hardware holds, from a machine config, scene and volume.

Pure computation: the fixed-point camera (``dse.geometry.rdpfixed``), the VMU banks of
every node, the c/alpha tables (VCP words from the transfer function), word widths and
the unit structure.  Refuses what the twin does not build (InputError, before anything is
elaborated).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..geometry.rdpfixed import (COORD_LIMIT_BITS, FixedCamera, fixed_camera, fixed_setup,
                                 level_thresholds)
from ..geometry.raysetup import IN_PLANE_AXES
from ..machine.timing import vcp_depth
from .clocks import _refuse, rtl_clocks

__all__ = ["RtlParams", "rtl_params", "MAX_N", "MAX_SCREEN_EDGE", "MAX_WORD_BITS",
           "round_div", "design_params", "view_loads"]

#: Largest machine the twin builds (volume.n), and screen edge (pixels).
MAX_N = 32
MAX_SCREEN_EDGE = 64
#: Widest K / alpha word: a VCP product of two words fits an 18 x 18 DSP block; the node's
#: division by 2^b - 1 is proved for every b in docs/rtl.md and checked exhaustively for
#: b = 1 ... 16 by ``python -m dse.bench.rtl --rounding``.
MAX_WORD_BITS = 16


def round_div(p: int, bits: int) -> int:
    """round(p / (2^b - 1)) for 0 <= p <= (2^b - 1)^2, as the VCP node computes it:
    t = p + 2^(b-1); (t + (t >> b)) >> b  (no divider)."""
    t = p + (1 << (bits - 1))
    return (t + (t >> bits)) >> bits


@dataclass(frozen=True)
class RtlParams:
    """Everything elaboration needs (all integers), from :func:`rtl_params`; the units
    (``rdp`` ... ``sp``, ``top.Machine``) take it as ``p``."""
    n: int
    nodes: int
    passes: int                 # planes per node, ceil(n / nodes)
    levels: int                 # VCP tree levels
    dims: tuple                 # volume (nx, ny, nz)
    frac_bits: int              # F of the fixed-point set-up
    word_bits: int              # signed coordinate words of the RDP
    width: int
    height: int
    cam: FixedCamera
    culling: bool
    delta_levels: int           # Delta-d tables
    thresholds: tuple           # squared bin edges (2F fraction bits)
    bits: int                   # K / alpha word (VCP word)
    lut: np.ndarray             # (levels, 256, 4) int: K0, K1, K2, alpha as VCP words
    banks: tuple                # banks[k][a]: node k's bank of axis a (list of ints)
    fifo_depths: tuple          # rdp->pvm, pvm->lut, lut->vcp, vcp->sp
    vcp_stages: int             # register stages per VCP level
    continuous: bool = False    # vmu.interpolation: continuous (bilinear on each plane)
    reads: int = 1              # bank reads per plane and ray: 4 continuous, 1 discrete
    split_banks: bool = False   # continuous with vmu.split_banks: 4 parity banks per bank
    split: tuple = ()           # split[k][a][2 qb + qc]: node k's axis-a bank of parity (qb, qc)
    spans: bool = False         # rdp.cull_mode: spans (with culling): the RDP visits spans only
    span_table: tuple = ()      # per row (first, last) column dispatched, or None (none is)
    clocks: object = None       # the unit times in clocks (clocks.RtlClocks)
    retimed: bool = False       # rtl.retimed: built for its clock (docs/rtl.md, "Retimed")

    @property
    def scale(self) -> int:
        """2^b - 1: the VCP word of 1 (an opaque alpha' of 0 is word 0, transparent 1 this)."""
        return (1 << self.bits) - 1

    @property
    def leaves(self) -> int:
        """Leaves of the unfolded VCP tree: 2^levels (the planes padded with identities)."""
        return 1 << self.levels

    def bank_shape(self, a: int) -> tuple:
        """(n_b, n_c): the sizes of axis a's planes along its in-plane axes b and c."""
        return _shape(self.dims, a)


def check_size(cfg) -> None:
    """Refuse machines and screens larger than the twin builds (InputError naming the key;
    checked before anything else, so a large config costs nothing)."""
    n, w, h = cfg.volume.n, cfg.screen.width, cfg.screen.height
    if n > MAX_N or n < 2:
        _refuse("volume.n", n, f"must be in 2 ... {MAX_N} for the register-transfer twin "
                "(its simulation and synthesis grow as n^3)")
    if w > MAX_SCREEN_EDGE or h > MAX_SCREEN_EDGE:
        _refuse("screen.width" if w > MAX_SCREEN_EDGE else "screen.height",
                w if w > MAX_SCREEN_EDGE else h,
                f"must be at most {MAX_SCREEN_EDGE} pixels for the register-transfer twin")


def check_supported(cfg, scene) -> None:
    """Refuse the configurations of machine ``cfg`` and ``scene`` the twin does not build:
    an InputError naming the key, its value and (where there is one) the --set that fixes
    it.  Returns None when the twin builds it."""
    check_size(cfg)
    if cfg.rdp.setup_bits is None:
        _refuse("rdp.setup_bits", None, "must be set: the twin's RDP works in fixed point",
                "--set rdp.setup_bits=16")
    for key, v in (("lut.output_bits", cfg.lut.output_bits),
                   ("vcp.datapath_bits", cfg.vcp.datapath_bits)):
        if v is None or not 2 <= v <= MAX_WORD_BITS:
            _refuse(key, v, f"must be an integer in 2 ... {MAX_WORD_BITS} for the twin "
                    "(its LUT and VCP words)", f"--set {key}=8")
    if cfg.lut.delta_d_levels == "exact":
        _refuse("lut.delta_d_levels", "exact", "must be an integer for the twin (one table "
                "per Delta-d bin)", "--set lut.delta_d_levels=4")
    if cfg.lut.delta_d_levels > 16:
        _refuse("lut.delta_d_levels", cfg.lut.delta_d_levels, "must be at most 16 for the twin")
    if cfg.vmu.interpolation not in ("discrete", "continuous"):
        _refuse("vmu.interpolation", cfg.vmu.interpolation, "must be discrete or continuous: "
                "the twin builds those two models (docs/rtl.md)")
    if cfg.memory.kind != "sram":
        _refuse("memory.kind", cfg.memory.kind, "must be sram for the twin (its banks are "
                "synchronous RAMs that deliver a read in one clock)")
    if cfg.rdp.order != "scanline":
        _refuse("rdp.order", cfg.rdp.order, "must be scanline for the twin (its RDP scans "
                "rows left to right)")
    checks = (("memory.organisation", cfg.memory.organisation, "triplicated"),
              ("vcp.arity", cfg.vcp.arity, 2), ("pvm.count", cfg.pvm.count, 1),
              ("rdp.count", cfg.rdp.count, 1), ("rdp.dispatch", cfg.rdp.dispatch, "pixels"),
              ("run.frames", cfg.run.frames, 1), ("memory.copies", cfg.memory.copies, 3))
    for key, v, want in checks:
        if v != want:
            _refuse(key, v, f"must be {want!r} for the twin (the only one it builds)")
    if scene.transfer.model != "value":
        _refuse("transfer.model", scene.transfer.model, "must be value for the twin")
    opts = scene.render
    if opts.early_ray_termination is not None or opts.empty_space_skipping is not None:
        _refuse("render.early_ray_termination", opts.early_ray_termination,
                "must be off (with render.empty_space_skipping) for the twin")
    sp = scene.sp
    for key in ("depth_shading", "histogram_equalization"):
        if getattr(sp, key):
            _refuse(f"sp.{key}", True, "must be off for the twin (its SP stores pixels only)")
    rtl_clocks(cfg)                  # every unit time a whole number of clocks


def _node_banks(data: np.ndarray, n: int, nodes: int, passes: int) -> tuple:
    """banks[k][a]: flat list, address m * (n_b n_c) + ib * n_c + ic holds plane
    i = k + m * nodes of axis a (0 past the volume)."""
    views = (data.transpose(1, 2, 0), data.transpose(0, 2, 1), data)    # [b, c, i]
    out = []
    for k in range(nodes):
        per_axis = []
        for a in range(3):
            v = views[a]
            nb, nc, na = v.shape
            words = np.zeros((passes, nb, nc), dtype=np.int64)
            for m in range(passes):
                i = k + m * nodes
                if i < na:
                    words[m] = v[:, :, i]
            per_axis.append(words.reshape(-1).tolist())
        out.append(tuple(per_axis))
    return tuple(out)


def split_banks(banks: tuple, shapes: tuple, passes: int) -> tuple:
    """Each bank in four by the parity of its in-plane voxel (b, c): bank (qb, qc) holds
    voxel (b, c) of plane pass m at m * (hb hc) + (b // 2) * hc + c // 2, with
    hb = ceil(n_b / 2), hc = ceil(n_c / 2) (0 where no voxel falls)."""
    out = []
    for node in banks:
        per_axis = []
        for a, words in enumerate(node):
            nb, nc = shapes[a]
            hb, hc = (nb + 1) // 2, (nc + 1) // 2
            w = np.asarray(words, dtype=np.int64).reshape(passes, nb, nc)
            quarters = []
            for qb in (0, 1):
                for qc in (0, 1):
                    q = np.zeros((passes, hb, hc), dtype=np.int64)
                    part = w[:, qb::2, qc::2]
                    q[:, :part.shape[1], :part.shape[2]] = part
                    quarters.append(q.reshape(-1).tolist())
            per_axis.append(tuple(quarters))
        out.append(tuple(per_axis))
    return tuple(out)


def span_table(hit: np.ndarray) -> tuple:
    """Per screen row: (x_first, x_last), the first and last column whose ray passes the
    box test (docs/machine-model.md, "The RDP's culling"), or None for a row with none.
    ``hit``: (h, w) bool."""
    out = []
    for row in np.asarray(hit, dtype=bool):
        cols = np.flatnonzero(row)
        out.append((int(cols[0]), int(cols[-1])) if cols.size else None)
    return tuple(out)


def lut_words(emulator, bits: int) -> np.ndarray:
    """(levels, 256, 4) VCP words of ``bits`` bits of the twin's tables, computed by the
    twin's own code (``lut.lut_contents``) from the scene's transfer function and the
    machine's ``lut`` section (``emulator``: read for its ``scene`` and ``cfg`` only, never
    its tables, so an error in either table shows as an image difference)."""
    from .lut import lut_contents
    lut = emulator.cfg.lut
    return np.asarray(lut_contents(emulator.scene.transfer, int(lut.delta_d_levels),
                                   int(lut.output_bits), bits), dtype=np.int64)


def rtl_params(cfg, scene, emulator, camera) -> RtlParams:
    """The twin's :class:`RtlParams` for machine ``cfg`` rendering ``scene`` through
    ``camera`` (``emulator``: the machine emulator loaded with the scene's volume, for its
    masked voxels and tables).  Raises InputError for what the twin does not build
    (:func:`check_supported`) or a volume edge below 2 voxels."""
    check_supported(cfg, scene)
    n = cfg.volume.n
    nodes = cfg.vmu_nodes
    passes = math.ceil(n / nodes)
    F = cfg.rdp.setup_bits
    w, h = cfg.screen.width, cfg.screen.height
    cam = fixed_camera(camera, w, h, F)
    dims = tuple(int(x) for x in emulator.volume.dims)
    if any(d < 2 for d in dims):
        _refuse("volume", list(dims), "every edge must be at least 2 voxels for the twin")
    bits = int(cfg.vcp.datapath_bits)
    L = int(cfg.lut.delta_d_levels)
    f = cfg.fifo
    continuous = cfg.vmu.interpolation == "continuous"
    split = continuous and bool(cfg.vmu.split_banks)
    banks = _node_banks(np.asarray(emulator.data), n, nodes, passes)
    spans = bool(cfg.rdp.culling) and cfg.rdp.cull_mode == "spans"
    table = span_table(fixed_setup(cam, dims).hit.reshape(h, w)) if spans else ()
    return RtlParams(
        n=n, nodes=nodes, passes=passes, levels=vcp_depth(n, 2), dims=dims, frac_bits=F,
        word_bits=COORD_LIMIT_BITS + F + 2, width=w, height=h, cam=cam,
        culling=bool(cfg.rdp.culling), delta_levels=L, thresholds=tuple(level_thresholds(L, F)),
        bits=bits, lut=lut_words(emulator, bits),
        banks=banks,
        fifo_depths=(f.rdp_pvm, f.pvm_lut, f.lut_vcp, f.vcp_sp),
        vcp_stages=int(cfg.vcp.node_pipeline_stages),
        continuous=continuous, reads=4 if continuous and not split else 1,
        split_banks=split, spans=spans, span_table=table, clocks=rtl_clocks(cfg),
        retimed=bool(cfg.rtl.retimed),
        split=split_banks(banks, tuple(_shape(dims, a) for a in range(3)), passes)
        if split else ())


def design_params(p: RtlParams) -> RtlParams:
    """The twin ``p`` without its view: what the hardware is built from (the config
    only).  The camera, the volume and its edges, the tables' contents and the span table
    are the view's, loaded at run time (:func:`view_loads`); the tables' and banks'
    initial contents are zeros."""
    import dataclasses
    return dataclasses.replace(p, cam=None, dims=None, lut=np.zeros_like(p.lut), banks=None,
                               split=(), span_table=())


def view_loads(p: RtlParams) -> dict:
    """What the SCU loads for the view of the twin ``p``: ``cam`` (the 18 camera words
    o0, oc, oq, d0, dc, dq), ``dims`` (the volume's edges), ``banks`` ([(bank number,
    words)] in the design's layout: planes of n x n voxels, of ceil(n/2) x ceil(n/2) with
    split banks) and ``tables`` ([(table number, words)]: K0, K1, K2, alpha' packed)."""
    from .lut import lut_tables, pack_entry
    n = p.n
    full = []
    for node in p.banks:
        per = []
        for a, words in enumerate(node):
            nb, nc = p.bank_shape(a)
            w = np.zeros((p.passes, n, n), dtype=np.int64)
            w[:, :nb, :nc] = np.asarray(words, dtype=np.int64).reshape(p.passes, nb, nc)
            per.append(w.reshape(-1).tolist())
        full.append(tuple(per))
    if p.split_banks:
        q = split_banks(tuple(full), ((n, n),) * 3, p.passes)
        banks = [(12 * k + 4 * a + j, q[k][a][j]) for k in range(p.nodes) for a in range(3)
                 for j in range(4)]
    else:
        banks = [(3 * k + a, full[k][a]) for k in range(p.nodes) for a in range(3)]
    words = [pack_entry(*[int(x) for x in p.lut[lv, v]], p.bits)
             for lv in range(p.delta_levels) for v in range(256)]
    c = p.cam
    cam = [*c.o0, *c.oc, *c.oq, *c.d0, *c.dc, *c.dq] if c is not None else []
    return {"cam": cam, "dims": list(p.dims),
            "banks": banks, "tables": [(k, words) for k in range(lut_tables(p))]}


def _shape(dims, a) -> tuple:
    """(n_b, n_c): the in-plane sizes of axis a's planes."""
    b, c = IN_PLANE_AXES[a]
    return dims[b], dims[c]
