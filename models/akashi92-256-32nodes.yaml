# Variant: fewer VMU nodes than planes: 32 processors for a 256^3 volume. Node k holds the
# planes k, k + 32, ... (ceil(256 / 32) = 8 of each orientation), so a ray takes 8 memory
# cycles; the VCP tree has 32 leaves (5 levels).
schema_version: 1
name: akashi92-256-32nodes
description: 256^3 volume on 32 VMU nodes (8 planes per node, 8 memory cycles per ray)

volume:
  n: 256                 # voxels per edge (variant)
vmu:
  nodes: 32              # VMU nodes (variant: 32 processors); ceil(n / nodes) planes each

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
