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
from .geometry.view import resolve_geometry
from .machine.dispatch import ray_stream
from .machine.timing import machine_timing
from .tiers.dispatch import check_allow, check_fidelity, run_tier
from .tiers.result import TimingResult

__all__ = ["simulate", "resolve_geometry", "ray_stream", "run_tier"]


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
    predicts (``cost_fpga_fit`` says how far that fit is trusted; docs/rtl.md).
    Raises :class:`dse.errors.InputError` for bad input.
    """
    check_fidelity(fidelity)             # before the geometry and the stream are built
    allow = check_allow(allow)
    t0 = time.perf_counter()
    geom = resolve_geometry(cfg, scene, source, base_dir)
    result = run_tier(fidelity, machine_timing(cfg), ray_stream(cfg, geom), kernel=kernel,
                      allow=allow, seed=seed)
    cost = dict(result.cost)
    extra = {**result.extra, "scene": geom.name, "volume_dims": list(geom.dims)}
    from .rtl.fit import fpga_fields
    fpga = fpga_fields(cfg)
    if fpga is not None and cost:
        cost.update(fpga[0])
        extra["cost_fpga_fit"] = fpga[1]
    return replace(result, wall_s=time.perf_counter() - t0, cost=cost, extra=extra)
