# The analytic tier as a surrogate of the event tier, with error bars.
#
# Two unit times are treated as unknown: the RDP's set-up time per ray and the VCP node
# latency. The "observations" are event-tier frame times computed at known values
# (rdp.ray_setup_ns = 62, vcp.node_latency_ns = 71) on configurations chosen so that each
# unknown is the bottleneck somewhere (see the comments); the likelihood runs the analytic
# tier, so a run takes seconds. The posterior should bracket 62 and 71. Each value was made with
#   dse simulate models/akashi92.yaml --fidelity event --json \
#     --set volume.n=128 --set screen.width=128 --set screen.height=128 \
#     --set rdp.ray_setup_ns=62 --set vcp.node_latency_ns=71 --set KEY=VALUE ...
# (frame_time_s of the output); sigma_rel: 0.5 % is the error accepted from the surrogate.
#
#   dse calibrate sweeps/calibrate/surrogate-event.yaml
schema_version: 1
name: surrogate-event
description: >-
  RDP set-up time and VCP node latency of the analytic tier, recovered from event-tier frame
  times at known values (62 ns and 71 ns), with predictions across memory cycle times.
model: ../../models/akashi92.yaml
scene: standard
fidelity: analytic

parameters:
  rdp.ray_setup_ns: {prior: uniform, low: 5, high: 250}
  vcp.node_latency_ns: {prior: loguniform, low: 5, high: 500}

observations:
  - label: "fast memory: VCP-bound"
    set: {volume.n: 128, screen.width: 128, screen.height: 128, memory.cycle_ns: 30}
    frame_time_s: 0.000659554
    sigma_rel: 0.005
  - label: "fast memory, 4-stage VCP nodes: RDP-bound"
    set: {volume.n: 128, screen.width: 128, screen.height: 128, memory.cycle_ns: 30,
          vcp.node_pipeline_stages: 4}
    frame_time_s: 0.000576034
    sigma_rel: 0.005
  - label: "the paper's memory: PVM-bound"
    set: {volume.n: 128, screen.width: 128, screen.height: 128, memory.cycle_ns: 100}
    frame_time_s: 0.000928744
    sigma_rel: 0.005
  - label: "every pixel dispatched: RDP-bound"
    set: {volume.n: 128, screen.width: 128, screen.height: 128, memory.cycle_ns: 30,
          vcp.node_pipeline_stages: 4, rdp.culling: false}
    frame_time_s: 0.00101642
    sigma_rel: 0.005

walkers: 32
steps: 2000
burn: 500
thin: 1
seed: 20260101

predict:
  quantity: frame_time_s
  draws: 200
  # The 512^3 machine on a 512 x 512 screen, across the era's memory cycles.
  axes:
    memory.cycle_ns: [25, 50, 75, 100, 150, 190]
