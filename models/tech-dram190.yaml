# Technology: the paper's machine on late-1980s DRAM in random access (150-260 ns cycle,
# typical 1 Mbit DRAM data-sheet figures of the late 1980s: 80-150 ns access,
# 150-260 ns random cycle; an assumption, no single part cited): 190 ns per memory cycle.
schema_version: 1
name: tech-dram190
description: akashi92 on late-1980s random-access DRAM (190 ns cycle)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): an SRAM, as memory.kind is sram (a DRAM part needs memory.kind: page_dram)
  cycle_ns: 190          # ns; late-1980s 1 Mbit DRAM random cycle 150-260 ns (assumption, see above)
