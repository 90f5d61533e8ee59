# Frame time over volume size and memory cycle: a 4 x 12 grid on two scenes (~80 points).
# The headline question: how fast must the memory be for real time at each n?
schema_version: 1
name: n-by-cycle
description: volume size n (64 ... 512, log) by memory cycle (25 ... 190 ns, linear)
model: ../models/akashi92.yaml
scenes: [standard, ../models/scenes/close-oblique.yaml]
design: grid
axes:
  volume.n: {from: 64, to: 512, steps: 4, scale: log}       # 64, 128, 256, 512
  memory.cycle_ns: {from: 25, to: 190, steps: 12, scale: linear}  # every 15 ns
derived:
  memory.part: null   # the memory cycle is a technology axis here, not a chip's: not costed (docs/cost.md)
  vmu.nodes: volume.n
  # Units the paper leaves open are tied to the memory cycle (docs/machine-model.md):
  rdp.ray_setup_ns: memory.cycle_ns / 2
  sp.pixel_ns: memory.cycle_ns / 2
constraints:
  - max(scene.nx, scene.ny, scene.nz) <= volume.n
fidelity: analytic
outputs: [timing]
