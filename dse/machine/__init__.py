"""The machine's units as components on the event kernel, and their timing."""

from .assemble import pick_bottleneck, run_event, simulate_event
from .hardware import hardware_cost, memory_bytes
from .lanes import LanePlan, lane_plan
from .raystream import RayStream, full_stream, stream_from_mask, stream_from_positions
from .timing import MachineTiming, UnitTiming, machine_timing, ns_to_ps, vcp_depth

__all__ = ["pick_bottleneck", "run_event", "simulate_event", "RayStream", "full_stream",
           "stream_from_mask", "stream_from_positions", "MachineTiming", "UnitTiming",
           "machine_timing", "ns_to_ps", "vcp_depth", "hardware_cost", "memory_bytes",
           "LanePlan", "lane_plan"]
