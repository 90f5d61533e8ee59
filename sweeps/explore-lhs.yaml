# A space-filling look at the whole timing space: 512 Latin-hypercube points over continuous
# ranges (and a list), with derived values and a constraint.  Change seed for another draw.
schema_version: 1
name: explore-lhs
description: Latin hypercube over memory, LUT, VCP and RDP timing, three volume sizes
model: ../models/akashi92.yaml
scenes: [standard]
design: lhs
samples: 512
seed: 20240601
axes:
  volume.n: [128, 256, 512]
  memory.cycle_ns: {from: 25, to: 190, scale: log}
  lut.latency_ns: {from: 10, to: 100}
  vcp.node_latency_ns: {from: 20, to: 320, scale: log}
  vcp.node_pipeline_stages: {from: 1, to: 8}       # an integer key: values are rounded
  rdp.ray_setup_ns: {from: 10, to: 200}
  vmu.interpolation: [discrete, continuous]
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  vmu.nodes: volume.n
  vmu.split_banks: "vmu.interpolation == 'continuous' and memory.cycle_ns > 100"
constraints:
  # A set-up slower than two memory cycles would starve the PVM: not an interesting design.
  - rdp.ray_setup_ns <= 2 * memory.cycle_ns
fidelity: analytic
outputs: [timing]
