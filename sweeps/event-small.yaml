# The event tier (the reference) in a sweep: small screens keep each point to milliseconds.
# Bounded FIFOs and per-unit stalls are simulated ray by ray; compare with the analytic tier by
# running the same file with fidelity: analytic into another --out folder.
schema_version: 1
name: event-small
description: event-tier check on 64 x 64 screens over FIFO depth and memory cycle
model: ../models/akashi92.yaml
scenes: [standard, ../models/scenes/close-oblique.yaml]
design: grid
axes:
  memory.cycle_ns: [25, 100, 190]
  fifo.rdp_pvm: [1, 4]
  vcp.node_pipeline_stages: [1, 4]
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  screen.width: 64
  screen.height: 64
  volume.n: 256
  vmu.nodes: 256
fidelity: event
outputs: [timing]
