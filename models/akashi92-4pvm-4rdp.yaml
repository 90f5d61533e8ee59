# Variant: four ray pipelines, each fed by its own RDP (pixels interleaved among the RDPs).
# The RDPs are no longer the limit; the one SP (50 ns per pixel) is.
schema_version: 1
name: akashi92-4pvm-4rdp
description: akashi92 with 4 ray pipelines and 4 RDPs (pixels interleaved), one SP

pvm:
  count: 4               # ray pipelines, each with its own copy of the volume (variant)
rdp:
  count: 4               # one RDP per pipeline; pixel q belongs to RDP q mod 4 (variant)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
