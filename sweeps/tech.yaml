# Memory technology against ray pipelines: 1990s DRAM to SRAM and a modern 2 ns memory, with
# 1, 2 or 4 pipelines fed by one RDP or one RDP each, on the standard 512^3 view (exact tier).
# Where the memory is fast the RDP (50 ns per ray), the SP (50 ns per pixel) or the VCP
# (80 ns per node, not pipelined) limits instead: the bottleneck column says which.
#   dse sweep sweeps/tech.yaml            results in out/tech/results.sqlite (seconds)
schema_version: 1
name: tech
description: memory cycle (2 ... 190 ns) x pipelines (1, 2, 4) x RDPs (1 or one per pipeline)
model: ../models/akashi92.yaml
scenes: [standard]
design: grid
axes:
  memory.cycle_ns: [2, 10, 25, 50, 100, 150, 190]   # modern on-chip, SRAM ... 1980s DRAM (typical data-sheet ranges; assumption)
  pvm.count: [1, 2, 4]
  rdp.count: [1, 2, 4]
constraints:
  - rdp.count == 1 or rdp.count == pvm.count          # one RDP, or one per pipeline
fidelity: auto
outputs: [timing]
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
