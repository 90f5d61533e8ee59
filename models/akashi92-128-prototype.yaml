# Variant: the 128^3 prototype the paper plans next: n = 128 with one VMU node per plane,
# everything else as the 512^3 machine (the paper gives no other figures for it).
schema_version: 1
name: akashi92-128-prototype
description: the planned 128^3 prototype (n = 128, 128 VMU nodes), 512 x 512 screen

volume:
  n: 128                 # voxels per edge (paper: a 128^3 prototype is planned)
vmu:
  nodes: 128             # one node per plane, as in the paper's design (assumption)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
