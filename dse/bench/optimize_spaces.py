"""The benchmark's design spaces: finite grids of the paper's machine, 2 to 4 objectives.

Each space: ``scenes`` (the workload: ``standard`` or a scene file), ``derived``,
``parameters`` (every one a list of choices, so the space can be enumerated),
``objectives``, ``constraints`` (on results and on parameters); ``model`` and
``fidelity`` default to the paper's machine and ``auto``.  They differ in which
parameters move, which objectives are asked and where the front lies, so a method is
not tuned to one.  Adding an objective is one line: the cost measures
(``cost.price_usd``, ``power_w``) go into a space's ``objectives`` like
``cost.vcp_nodes`` (a ``cost.*`` field is known from the design before it is timed:
:mod:`dse.optimize.known`).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["SPACES", "MODELS", "QUICK"]

MODELS = Path(__file__).resolve().parents[2] / "models"
_CLOSE = str(MODELS / "scenes" / "close-oblique.yaml")

_PAPER_512 = {
    "scenes": ["standard"],
    "derived": {"volume.n": 512},
    "parameters": {
        "memory.cycle_ns": [20, 25, 30, 35, 40, 50, 60, 70, 80, 100, 120, 150],
        "vmu.nodes": [128, 192, 256, 384, 512],
        "vcp.node_latency_ns": [20, 40, 80, 120],
        "vcp.node_pipeline_stages": [1, 2, 3, 4]},
    "objectives": {"frame_time_s": "min", "cost.vcp_nodes": "min",
                   "memory.cycle_ns": "max"},
    # At most 10 voxels per ns from the volume memory.
    "constraints": ["frame_time_s <= 1/30", "vmu.nodes / memory.cycle_ns <= 10"]}

_PARTS = {
    "scenes": ["standard"],
    "derived": {"volume.n": 256},
    "parameters": {
        "memory.part": ["hm628128-10", "lh52256c-70", "is61wv12816dbll-10",
                        "is61wv12816dbll-8"],
        "memory.cycle_ns": [10, 20, 35, 50, 70, 100, 150],
        "vmu.nodes": [32, 64, 128, 256],
        "vcp.node_latency_ns": [20, 40, 80, 160],
        "pvm.count": [1, 2]},
    "objectives": {"frame_time_s": "min", "cost.price_usd": "min", "power_w": "min"},
    "constraints": ["frame_time_s <= 1/30"]}

#: name -> space (see the module docstring).
SPACES = {
    "paper-64": {
        "scenes": ["standard"],
        "derived": {"volume.n": 64, "rdp.count": "pvm.count"},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 130, 160, 200],
            "vmu.nodes": [8, 16, 32, 64],
            "vcp.node_latency_ns": [40, 80, 120, 160, 240],
            "vcp.node_pipeline_stages": [1, 2, 3, 4],
            "pvm.count": [1, 2, 4]},
        "objectives": {"frame_time_s": "min", "cost.vcp_nodes": "min",
                       "memory.cycle_ns": "max"},
        "constraints": ["frame_time_s <= 1/30"]},
    "close-oblique-256": {
        "scenes": [_CLOSE],
        "derived": {"volume.n": 256, "rdp.count": "pvm.count"},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 130, 160, 200],
            "vmu.nodes": [32, 64, 128, 256],
            "lut.latency_ns": [20, 35, 50, 80],
            "sp.pixel_ns": [25, 50, 100],
            "pvm.count": [1, 2, 4],
            "rdp.culling": [True, False]},
        "objectives": {"frame_time_s": "min", "cost.luts": "min", "sp.pixel_ns": "max"},
        "constraints": ["frame_time_s <= 0.05"]},
    # Three objectives, ~1,000 designs.
    "paper-512": _PAPER_512,
    "oblique-luts": {
        "scenes": [_CLOSE],
        "derived": {"volume.n": 256, "rdp.count": "pvm.count"},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 130, 160],
            "vmu.nodes": [32, 64, 128, 256],
            "lut.latency_ns": [20, 35, 50, 80],
            "lut.pipeline_stages": [1, 2],
            "pvm.count": [1, 2, 4, 8]},
        "objectives": {"frame_time_s": "min", "cost.luts": "min", "lut.latency_ns": "max"},
        "constraints": ["frame_time_s <= 0.05"]},
    "standard-banks": {
        "scenes": ["standard"],
        "derived": {"volume.n": 256},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 60, 80, 100, 140, 200],
            "vmu.nodes": [32, 64, 128, 256],
            "pvm.count": [1, 2, 3, 4],
            "rdp.ray_setup_ns": [25, 50, 100, 200],
            "sp.pixel_ns": [25, 100]},
        "objectives": {"frame_time_s": "min", "cost.memory_banks": "min",
                       "rdp.ray_setup_ns": "max"},
        "constraints": ["frame_time_s <= 1/60"]},
    # Four objectives, ~1,000 designs.
    "paper-512-latency": dict(_PAPER_512, objectives={
        "frame_time_s": "min", "cost.vcp_nodes": "min", "memory.cycle_ns": "max",
        "latency_s": "min"}),
    "oblique-latency": {
        "scenes": [_CLOSE],
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 130, 160],
            "vmu.nodes": [32, 64, 128, 256],
            "vcp.node_latency_ns": [20, 40, 80, 160],
            "vcp.node_pipeline_stages": [1, 2, 4, 8],
            "rdp.culling": [True, False]},
        "derived": {"volume.n": 256},
        "objectives": {"frame_time_s": "min", "latency_s": "min", "cost.vcp_nodes": "min",
                       "memory.cycle_ns": "max"},
        "constraints": ["frame_time_s <= 0.05"]},
    "standard-four": {
        "scenes": ["standard"],
        "derived": {"volume.n": 256, "rdp.count": "pvm.count"},
        "parameters": {
            "memory.cycle_ns": [20, 30, 40, 50, 70, 100, 140, 200],
            "vmu.nodes": [32, 64, 128, 256],
            "pvm.count": [1, 2, 3, 4],
            "lut.latency_ns": [15, 25, 35, 50, 70, 100, 140, 200]},
        "objectives": {"frame_time_s": "min", "cost.luts": "min", "lut.latency_ns": "max",
                       "memory.cycle_ns": "max"},
        "constraints": ["frame_time_s <= 1/30"]},
    # Cost on real parts (docs/cost.md): the memory chip a design parameter; a part slower
    # than the memory cycle is stored infeasible.  Three objectives, then four.
    "parts-price": _PARTS,
    "parts-price-latency": dict(_PARTS, objectives={
        "frame_time_s": "min", "cost.price_usd": "min", "power_w": "min", "latency_s": "min"}),
}

#: The spaces of ``--quick``: one of three objectives and one of four.
QUICK = ("paper-512", "paper-512-latency")
