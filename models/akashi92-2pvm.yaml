# Variant: two ray pipelines (PVM with its own 3-copy volume, LUTs, VCP tree), fed by the one
# RDP in turn. Each PVM needs 100 ns per ray, so together they take a ray every 50 ns: the
# RDP's set-up (50 ns) and the SP's store (50 ns) now limit as much as the memory.
schema_version: 1
name: akashi92-2pvm
description: akashi92 with 2 ray pipelines (2 volume copies of 3 planes each), one RDP

pvm:
  count: 2               # ray pipelines, each with its own copy of the volume (variant)
rdp:
  count: 1               # one RDP deals the rays to the pipelines in turn (variant)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
