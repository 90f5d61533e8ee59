# The design axes the paper discusses, on two scenes, at the analytic tier (720 points, ~1 s).
#   dse sweep sweeps/paper-axes.yaml            results in out/paper-axes/results.sqlite
#   dse export out/paper-axes --csv paper-axes.csv
# Every key is described in docs/sweeps.md.
schema_version: 1
name: paper-axes
description: n, memory cycle, VCP node latency and pipelining, culling, discrete/continuous
model: ../models/akashi92.yaml
scenes:
  - standard                              # the built-in oblique view of the whole n^3 volume
  - ../models/scenes/close-oblique.yaml   # a 256 x 256 x 128 volume seen close up
design: grid
axes:
  volume.n: [64, 128, 256, 512]           # the paper's 512, and the planned 128 prototype
  memory.cycle_ns: [25, 50, 100, 150, 190]  # SRAM ... late-1980s DRAM (docs/sweeps.md)
  vcp.node_latency_ns: [40, 80, 160]
  vcp.node_pipeline_stages: [1, 4]        # 1 = a node finishes a ray before the next
  rdp.culling: [true, false]
  vmu.interpolation: [discrete, continuous]
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  vmu.nodes: volume.n                     # the paper's machine: one VMU node per plane
constraints:
  # The scene's volume must fit in the volume memory: drops close-oblique at n = 64 and 128.
  - max(scene.nx, scene.ny, scene.nz) <= volume.n
fidelity: analytic
outputs: [timing]
