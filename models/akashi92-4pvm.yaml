# Variant: four ray pipelines fed by the one RDP. The memory could take a ray every 25 ns,
# but the RDP (50 ns per ray set-up) and the SP (50 ns per pixel) cannot: they are the limit.
schema_version: 1
name: akashi92-4pvm
description: akashi92 with 4 ray pipelines (4 volume copies of 3 planes each), one RDP

pvm:
  count: 4               # ray pipelines, each with its own copy of the volume (variant)
rdp:
  count: 1               # one RDP deals the rays to the pipelines in turn (variant)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
