# Variant: a VCP tree of arity 4: ceil(log4 512) = 5 levels instead of 9, so a ray's way
# through the tree is 5 node times instead of 9 (each node composites 4 children).
schema_version: 1
name: akashi92-vcp4
description: akashi92 with a 4-ary VCP tree (5 levels instead of 9)

vcp:
  arity: 4               # children per VCP node (variant; paper: 2)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
