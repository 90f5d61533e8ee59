# Two workloads, one search: each gets its own front (dse optimize).
#   dse optimize sweeps/search-two-workloads.yaml --out out/search-two
#   dse report out/search-two
# Every key is described in docs/optimize.md.
schema_version: 1
name: search-two-workloads
description: culling, pipelines and memory speed for a 256^3 standard view and a close-up
model: ../models/akashi92.yaml
scenes:
  - standard                              # the whole 256^3 volume, oblique view
  - ../models/scenes/close-oblique.yaml   # a 256 x 256 x 128 volume seen close up
parameters:
  memory.cycle_ns: {low: 20, high: 200, log: true}
  vmu.nodes: {choices: [64, 128, 256]}
  pvm.count: {choices: [1, 2, 4]}
  rdp.culling: {choices: [true, false]}
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  volume.n: 256                           # the machine holds 256^3 voxels
  rdp.count: pvm.count                    # one RDP per pipeline
constraints:
  - "frame_time_s <= 1/30"
objectives: {frame_time_s: min, cost.luts: min, memory.cycle_ns: max}
budget: 80
batch: 8
seed: 0
fidelity: auto
