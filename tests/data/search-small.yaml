# A small search for the tests: 3 x 4 x 2 = 24 design points of a 32^3 standard view.
schema_version: 1
name: search-small
model: ../../models/akashi92.yaml
scenes: [standard]
parameters:
  memory.cycle_ns: {choices: [25, 50, 100]}
  vmu.nodes: {choices: [4, 8, 16, 32]}
  vcp.node_pipeline_stages: {low: 1, high: 2, integer: true}
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  volume.n: 32
constraints: ["frame_time_s <= 0.05"]
objectives: {frame_time_s: min, cost.vcp_nodes: min}
budget: 12
batch: 4
seed: 3
fidelity: analytic
