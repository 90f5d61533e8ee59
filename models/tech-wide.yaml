# Technology: a modern design. Every VMU node uses an on-chip SRAM block (FPGA/ASIC) at
# 500 MHz, wide enough to be split by parity so the continuous model's 4 reads are one
# access; the logic is pipelined to one ray per clock. Assumptions, not a product's figures:
# 2 ns per access and per pipeline stage.
schema_version: 1
name: tech-wide
description: modern on-chip wide SRAM at 500 MHz, continuous model in one cycle, pipelined units

memory:
  part: qdr4-72m-x36-1066     # the chip the banks are built of (models/parts/; docs/cost.md): a 72-Mbit QDR-IV SRAM, 0.94 ns a random read, the one kind of chip under this 2 ns cycle (every figure of it an assumption: models/parts/qdr4-72m-x36-1066.yaml)
  cycle_ns: 2            # ns; an on-chip SRAM block at 500 MHz (assumption)
vmu:
  interpolation: continuous  # the 4-voxel bilinear model of the paper
  split_banks: true      # wide/parity-split word: the 4 reads in one access (assumption)
rdp:
  ray_setup_ns: 2        # ns per ray, one 500 MHz clock (assumption: a pipelined RDP)
lut:
  latency_ns: 4          # ns per look-up, 2 clocks (assumption)
  pipeline_stages: 2     # a new ray every clock
vcp:
  node_latency_ns: 4     # ns per node operation, 2 clocks (assumption)
  node_pipeline_stages: 2  # a new ray every clock
sp:
  pixel_ns: 2            # ns per pixel store, one clock (assumption)
