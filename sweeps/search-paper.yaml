# A multi-objective search over the paper machine's design space (dse optimize).
#   dse optimize sweeps/search-paper.yaml --out out/search-paper
#   dse report out/search-paper
# Every key is described in docs/optimize.md.
schema_version: 1
name: search-paper
description: cheapest fast machines for the standard view of a 256^3 volume
model: ../models/akashi92.yaml
scenes: [standard]                 # the workloads; each gets its own front
parameters:                        # the design space
  memory.cycle_ns: {low: 20, high: 200}            # continuous
  vmu.nodes: {choices: [32, 64, 128, 256]}         # categorical
  vcp.node_pipeline_stages: {low: 1, high: 4, integer: true}
  pvm.count: {choices: [1, 2, 4]}
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  volume.n: 256                    # the workload's volume: 256^3 (the standard view)
  rdp.count: pvm.count             # one RDP per pipeline
constraints: ["frame_time_s <= 1/30"]   # on parameters and on results
objectives: {frame_time_s: min, cost.vcp_nodes: min, memory.cycle_ns: max}
budget: 60                         # evaluations per workload
algorithm: auto                    # Optuna's multi-objective TPE
seed: 0
fidelity: auto
