"""What a design costs: its parts checked against the config, then the cost fields.

:func:`machine_parts` reads the parts a config names (``memory.part``, ``logic.part``)
and refuses one that cannot meet it: a memory part of another kind than
``memory.kind`` (``sram`` needs an ``sram`` part, ``page_dram`` a ``dram``), one whose
cycle is longer than ``memory.cycle_ns``, a logic part that is not an FPGA.
:func:`cost_fields` gives the fields every result carries (docs/cost.md): in ``cost``
``memory_chips``, ``logic_devices``, ``price_usd`` and ``price_year``; beside it
``memory_reads``, ``energy_j``, ``power_w`` and ``cost_sources``.  A figure whose part
is not named is None.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Optional, Sequence

from ..config.part import FpgaPart, MemoryPart, is_part_name, load_part, part_path
from ..errors import InputError
from .rules import (bank_shapes, frame_energy_j, logic_devices, memory_chips,
                    memory_reads, reads_per_sample, shifter_luts)

__all__ = ["Parts", "PartMismatch", "machine_parts", "design_cost", "cost_fields", "COST_KEYS",
           "RESULT_KEYS", "part_label", "NO_PARTS"]

#: The keys this module adds to a result's ``cost``.
COST_KEYS = ("memory_chips", "logic_devices", "price_usd", "price_year")
#: The numeric keys it adds beside ``cost``.
RESULT_KEYS = ("memory_reads", "energy_j", "power_w")
#: The kind of memory part each ``memory.kind`` needs.
_PART_KIND = {"sram": "sram", "page_dram": "dram"}


class PartMismatch(InputError):
    """A part that cannot meet the config: of another kind, or slower than its cycle."""


@dataclass(frozen=True)
class Parts:
    """The parts of a config: each with the reference it was named by (None: none)."""
    memory: Optional[MemoryPart]
    memory_ref: Optional[str]
    logic: Optional[FpgaPart]
    logic_ref: Optional[str]


def part_label(part, ref: str) -> str:
    """``name (file)``: a shipped part's file relative to the models folder's parent."""
    where = f"models/parts/{ref}.yaml" if is_part_name(ref) else str(part_path(ref))
    return f"{part.name} ({where})"


def _memory_fit(cfg, part: MemoryPart, ref: str, source: str) -> None:
    """Refuse a memory part of the wrong kind or too slow for ``cfg`` (InputError)."""
    m = cfg.memory
    label = part_label(part, ref)
    want = _PART_KIND[m.kind]
    if part.kind != want:
        raise PartMismatch(f"memory.kind = {m.kind} needs a {want} part, and part {label} is "
                         f"kind {part.kind}", source=source, key="memory.part", value=ref,
                         fix=f"name a {want} part, or set memory.kind to match the part")
    if m.cycle_ns < part.cycle_ns:
        raise PartMismatch(f"memory.cycle_ns = {m.cycle_ns:g} is shorter than the read cycle "
                         f"of part {label}, cycle_ns = {part.cycle_ns:g}", source=source,
                         key="memory.part", value=ref,
                         fix=f"set memory.cycle_ns >= {part.cycle_ns:g} or name a faster part")


def machine_parts(cfg, source: str = "") -> Parts:
    """The parts ``cfg`` names, read and checked against it (see the module docstring):
    an InputError naming ``source`` (the machine), the key and the part file for a part
    file that is missing or bad, a :class:`PartMismatch` for a part that cannot meet
    ``cfg``."""
    mem_ref, logic_ref = cfg.memory.part, cfg.logic.part
    mem = logic = None
    if mem_ref is not None:
        mem = load_part(mem_ref, source, "memory.part")
        if not isinstance(mem, MemoryPart):
            raise PartMismatch(f"must be a memory part (sram or dram); part "
                             f"{part_label(mem, mem_ref)} is kind {mem.kind}",
                             source=source, key="memory.part", value=mem_ref)
        _memory_fit(cfg, mem, mem_ref, source)
    if logic_ref is not None:
        logic = load_part(logic_ref, source, "logic.part")
        if not isinstance(logic, FpgaPart):
            raise PartMismatch(f"must be an fpga part; part {part_label(logic, logic_ref)} is "
                             f"kind {logic.kind}", source=source, key="logic.part",
                             value=logic_ref)
    return Parts(mem, mem_ref, logic, logic_ref)


#: A config costed on no part.
NO_PARTS = Parts(None, None, None, None)


def _devices(cfg, parts: Parts, resources: Optional[Mapping[str, float]]) -> Optional[int]:
    """FPGAs for the fitted logic plus a skewed memory's shifters (None without a logic
    part or a fit)."""
    if parts.logic is None or resources is None:
        return None
    need = dict(resources)
    need["luts"] = need.get("luts", 0) + shifter_luts(cfg)
    dev = parts.logic
    try:
        return logic_devices(need, {"luts": dev.luts, "ffs": dev.ffs, "brams": dev.brams,
                                    "dsps": dev.dsps})
    except ValueError as exc:
        raise InputError(str(exc), key="logic.part", value=parts.logic_ref) from None


def _sources(cfg, parts: Parts, resources_source: str, counted: bool) -> dict[str, str]:
    """Which part and file gave each figure (``counted``: the reads were counted ray by
    ray by the memory's model)."""
    if counted:
        what = ("page-mode DRAM" if cfg.memory.kind == "page_dram" else "skewed memory")
        reads = (f"the model: each ray's voxel reads on the {what} (stored voxels in front "
                 "of the eye), summed over the frame's rays")
    else:
        reads = (f"the model: rays dispatched x {cfg.volume.n} planes x "
                 f"{reads_per_sample(cfg)} reads a sample (beams: each voxel once)")
    out = {"memory_reads": reads}
    mem = part_label(parts.memory, parts.memory_ref) if parts.memory else None
    dev = part_label(parts.logic, parts.logic_ref) if parts.logic else None
    if mem:
        out["memory_chips"] = f"{mem}: capacity_bits, width_bits"
    if dev:
        out["logic_devices"] = f"{dev}: luts, ffs, brams, dsps; the logic's resources: " \
                               f"{resources_source}"
    energy = ([f"{mem}: active_power_w, cycle_ns, standby_power_w"] if mem else []) + \
             ([f"{dev}: typical_power_w"] if dev else [])
    if energy:
        out["energy_j"] = "; ".join(energy)
        out["price_usd"] = "; ".join(
            ([f"{mem}: price_usd ({parts.memory.year})"] if mem else [])
            + ([f"{dev}: price_usd ({parts.logic.year})"] if dev else []))
    return out


def design_cost(cfg, parts: Parts, resources: Optional[Mapping[str, float]] = None) -> dict:
    """:data:`COST_KEYS` of ``cfg`` on its ``parts``, which the design alone decides (no
    frame is timed): memory_chips (None without a memory part), logic_devices (None
    without a logic part or a fit of the logic's ``resources``), price_usd and
    price_year (None when neither is costed; the year is the latest of the parts
    priced)."""
    mem, dev = parts.memory, parts.logic
    chips = None
    if mem is not None:
        chips = memory_chips(bank_shapes(cfg), 8 * cfg.volume.voxel_bytes, mem.width_bits,
                             mem.words)
    devices = _devices(cfg, parts, resources)
    price = year = None
    if mem is not None or devices is not None:
        price = (chips or 0) * (mem.price_usd if mem is not None else 0.0) + \
            (devices or 0) * (dev.price_usd if devices is not None else 0.0)
        year = max(p.year for p in (mem, dev if devices is not None else None)
                   if p is not None)
    return {"memory_chips": chips, "logic_devices": devices, "price_usd": price,
            "price_year": year}


def cost_fields(cfg, parts: Parts, *, rays_dispatched: int, frame_time_s: float,
                dims: Sequence[int], resources: Optional[Mapping[str, float]] = None,
                resources_source: str = "reports/rtl/fit.json",
                reads: Optional[int] = None) -> tuple[dict, dict]:
    """(the ``cost`` keys, the keys beside ``cost``) of one frame of ``cfg`` on its
    ``parts``: :data:`COST_KEYS` and :data:`RESULT_KEYS` plus ``cost_sources``.

    ``resources``: the logic's fitted FPGA resources (luts, ffs, brams, dsps), or None
    without a fit; ``dims``: the scene's volume (what beams read); ``reads``: the bank
    reads the memory's model counted ray by ray (``RayStream.memory_reads()``), None
    where it does not (:func:`dse.cost.rules.memory_reads`)."""
    counted = reads is not None
    reads = memory_reads(cfg, rays_dispatched, dims, reads)
    mem, dev = parts.memory, parts.logic
    voxel_bits = 8 * cfg.volume.voxel_bytes
    cost = design_cost(cfg, parts, resources)
    chips, devices = cost["memory_chips"], cost["logic_devices"]
    energy = power = None
    if mem is not None or devices is not None:
        energy = frame_energy_j(
            reads=reads if mem is not None else 0,
            chips_a_read=-(-voxel_bits // mem.width_bits) if mem is not None else 0,
            active_w=mem.active_power_w if mem is not None else 0.0,
            cycle_s=mem.cycle_ns * 1e-9 if mem is not None else 0.0,
            chips=chips or 0, standby_w=mem.standby_power_w if mem is not None else 0.0,
            frame_s=frame_time_s, devices=devices or 0,
            typical_w=dev.typical_power_w if devices is not None else 0.0)
        power = energy / frame_time_s if frame_time_s > 0 else None
    beside: dict[str, Any] = {"memory_reads": reads, "energy_j": energy, "power_w": power,
                              "cost_sources": _sources(cfg, parts, resources_source, counted)}
    return cost, beside

