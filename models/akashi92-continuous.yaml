# Variant: the continuous (bilinear) model on the paper's single-ported banks: each node reads
# the 4 voxels around its sample one after the other, so a ray takes 4 memory cycles.
schema_version: 1
name: akashi92-continuous
description: akashi92 with the continuous model on single-ported banks (4 cycles per ray)

vmu:
  interpolation: continuous  # paper: bilinear of the 4 voxels on the sample's plane
  split_banks: false     # assumption (the paper is silent): single-ported banks, 4 reads in turn

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
