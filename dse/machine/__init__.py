"""The machine's units as components on the event kernel, and their timing.

One module per unit (``scu``, ``rdp``, ``pvm``, ``lut``, ``vcp``, ``sp``) with the
contract of :mod:`.unit`; :mod:`.assemble` builds, connects and runs them; :mod:`.timing`
turns a machine config into integer-picosecond unit times; :mod:`.dispatch` builds a
frame's ray stream (:class:`.raystream.RayStream`); :mod:`.hardware` counts what the
machine takes to build.
"""

from .assemble import run_event
from .hardware import hardware_cost, memory_bytes
from .lanes import LanePlan, lane_plan
from .raystream import RayStream, full_stream, stream_from_mask, stream_from_positions
from .timing import MachineTiming, UnitTiming, machine_timing, ns_to_ps, vcp_depth

__all__ = ["run_event", "RayStream", "full_stream", "stream_from_mask",
           "stream_from_positions", "MachineTiming", "UnitTiming", "machine_timing",
           "ns_to_ps", "vcp_depth", "hardware_cost", "memory_bytes", "LanePlan", "lane_plan"]
