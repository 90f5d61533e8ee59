"""The library's front door for a timing question: a machine and a scene to a result.

    scene   -> its geometry       dse.geometry.view.resolve_geometry (a volume file: header only)
            -> the frame's rays   dse.machine.dispatch.ray_stream
    machine -> its unit times     dse.machine.timing.machine_timing
    both    -> the frame          dse.tiers.run_tier (one of the tiers)

:func:`simulate` does all four; the other names are the steps, for a caller who reuses
a ray stream over many machines (as sweeps do).
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

from .config.machine import MachineConfig
from .config.scene import SceneConfig
from .cost import NO_PARTS, PartMismatch, cost_fields, machine_parts
from .geometry.view import resolve_geometry
from .machine.dispatch import ray_stream
from .machine.timing import machine_timing
from .tiers.dispatch import check_allow, check_fidelity, run_tier
from .tiers.result import TimingResult

__all__ = ["simulate", "resolve_geometry", "ray_stream", "run_tier", "with_design_cost",
           "logic_resources"]


def simulate(cfg: MachineConfig, scene: SceneConfig | None = None, *, fidelity: str = "event",
             source: str = "(scene)", base_dir: Path | None = None, kernel=None,
             allow: tuple[str, ...] | None = None, seed: int = 0) -> TimingResult:
    """The frame timing of machine ``cfg`` on ``scene`` (the standard view when None).

    ``fidelity`` is one of :data:`dse.tiers.FIDELITIES` (default ``event``, the
    reference); ``auto`` picks the cheapest tier exact for ``cfg`` among ``allow``
    (default: all of :data:`dse.tiers.TIERS`).  ``source`` names the scene in messages
    and ``base_dir`` is where a relative volume path is read from.  ``kernel`` is the
    event kernel (default :mod:`dse.sim`); ``seed`` drives the sampled tier's draw (the
    same seed gives the same result).  The result also carries the scene's name and
    volume size, and, in ``cost``, the FPGA resources the register-transfer twin's fit
    predicts (``cost_fpga_fit`` says how far that fit is trusted; docs/rtl.md), and what
    the design costs on the parts it names (:func:`with_design_cost`; docs/cost.md).  A
    part that cannot meet ``cfg`` (:class:`dse.cost.PartMismatch`) leaves the cost fields
    null and says why in ``cost_infeasible`` (``dse simulate`` and sweeps refuse such a
    design).  Raises :class:`dse.errors.InputError` for bad input.
    """
    check_fidelity(fidelity)             # before the geometry and the stream are built
    allow = check_allow(allow)
    try:
        parts, infeasible = machine_parts(cfg, source="(machine)"), None
    except PartMismatch as exc:          # timed all the same; not costed on that part
        parts, infeasible = NO_PARTS, str(exc)
    t0 = time.perf_counter()
    geom = resolve_geometry(cfg, scene, source, base_dir)
    stream = ray_stream(cfg, geom)
    result = run_tier(fidelity, machine_timing(cfg), stream, kernel=kernel,
                      allow=allow, seed=seed)
    cost = dict(result.cost)
    extra = {**result.extra, "scene": geom.name, "volume_dims": list(geom.dims)}
    from .rtl.fit import fpga_fields
    fpga = fpga_fields(cfg)
    if fpga is not None and cost:
        cost.update(fpga[0])
        extra["cost_fpga_fit"] = fpga[1]
    result = with_design_cost(cfg, replace(result, cost=cost, extra=extra), geom.dims, parts,
                              reads=stream.memory_reads())
    if infeasible:
        result = replace(result, extra={**result.extra, "cost_infeasible": infeasible})
    return replace(result, wall_s=time.perf_counter() - t0)


def logic_resources(cfg: MachineConfig) -> dict | None:
    """The FPGA resources (luts, ffs, brams, dsps) of ``cfg``'s logic from the twin's
    committed fit (``dse.rtl.fit``, per pipeline times ``pvm.count``), or None without a
    fit.  With a memory part the volume is in memory chips, so the PVM's bank block RAMs
    are left out; without one the banks are the FPGA's block RAMs and stay in."""
    from .rtl.fit import RESOURCES, fpga_cost, load_fit
    fit = load_fit()
    if fit is None:
        return None
    if cfg.memory.part is not None:
        units = dict(fit["units"])
        pvm = dict(units["pvm"])
        pvm["brams"] = {**pvm["brams"], "a": 0.0, "b": 0.0}
        units["pvm"] = pvm
        fit = {**fit, "units": units}
    c = fpga_cost(cfg.vmu_nodes if cfg.memory.part is not None else cfg.volume.n, fit)
    return {r: c[f"fpga_{r}"] * cfg.pvm.count for r in RESOURCES}


def with_design_cost(cfg: MachineConfig, result: TimingResult, dims, parts=None,
                     source: str = "(machine)", reads: int | None = None) -> TimingResult:
    """``result`` with what the design costs (:func:`dse.cost.cost_fields`): in ``cost``
    memory_chips, logic_devices, price_usd, price_year; beside it memory_reads, energy_j,
    power_w, cost_sources.  ``dims``: the scene's volume; ``parts``: the config's parts
    when already read (else read and checked here, an InputError naming ``source``);
    ``reads``: the bank reads the frame's ray stream counted (``RayStream.memory_reads()``;
    None where every ray reads the machine's planes)."""
    parts = parts if parts is not None else machine_parts(cfg, source)
    resources = logic_resources(cfg) if parts.logic is not None else None
    cost, beside = cost_fields(cfg, parts, rays_dispatched=result.rays_dispatched,
                               frame_time_s=result.frame_time_s, dims=dims,
                               resources=resources, reads=reads)
    return replace(result, cost={**result.cost, **cost}, extra={**result.extra, **beside})
