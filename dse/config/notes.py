"""Warnings for input that is valid but probably not what was meant (pure; no printing).

``dse simulate``, ``render``, ``need`` and ``validate`` print each on stderr as
``warning: ...``; the run goes on.
"""

from __future__ import annotations

from .machine import MachineConfig

__all__ = ["machine_warnings"]


def machine_warnings(cfg: MachineConfig, source: str = "") -> list[str]:
    """What is strange about the valid machine ``cfg``: a one-voxel volume, an n that is not
    a power of two (and the padded VCP tree it brings).  One sentence per warning, each
    prefixed with ``source:`` when ``source`` is given; an empty list for a plain machine."""
    from ..machine.timing import vcp_depth
    where = f"{source}: " if source else ""
    n = cfg.volume.n
    out = []
    if n == 1:
        out.append(f"{where}volume.n = 1: the volume is one voxel, a box of zero size that "
                   "no pixel ray meets, so with culling on no ray is dispatched and the frame "
                   "takes 0 ns")
    elif n & (n - 1):
        nodes, arity = cfg.vmu_nodes, cfg.vcp.arity
        levels = vcp_depth(nodes, arity)
        pad = (f"; the VCP tree over its {nodes} VMU nodes (arity {arity}) is padded to "
               f"{arity ** levels} leaves, {levels} levels, and pays their latency"
               if nodes > 1 and arity ** levels != nodes else "")
        out.append(f"{where}volume.n = {n} is not a power of two (the paper's machine has "
                   f"n = 2^k){pad}")
    return out
