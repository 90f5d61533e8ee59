# Variant: the continuous model on banks split by coordinate parity: a node's bank is four
# banks (y and z even/odd), so the 4 voxels around a sample are read in one cycle and the
# machine is back at one pixel per memory cycle. The split costs 4 times the banks
# (cost.memory_banks), not more memory bytes.
schema_version: 1
name: akashi92-split-banks
description: akashi92, continuous model, banks split by coordinate parity (1 cycle per ray)

vmu:
  interpolation: continuous  # paper: bilinear of the 4 voxels on the sample's plane
  split_banks: true      # variant: 4 parity banks per bank, the 4 reads in one cycle

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
