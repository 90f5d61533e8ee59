# The paper's machine on a fast-page-mode DRAM of its time: Texas Instruments TMS44C256-10,
# 262,144 x 4 bits (data sheet SGMS034C, May 1989, revised June 1995):
#   tRAC (access from RAS) 100 ns, tRC (random read cycle) 190 ns, tPC (page-mode cycle) 55 ns;
#   512 rows x 512 columns; 512-cycle refresh in 8 ms (CAS-before-RAS).
# Each VMU node's bank of 512 x 512 one-byte voxels is two such chips side by side (4 + 4
# bits), so a DRAM row holds 512 voxels of the bank (one line of a plane).  A read in the open
# row costs tPC, any other tRC (docs/machine-model.md, "Page-mode DRAM").
schema_version: 1
name: akashi92-dram
description: akashi92 on TI TMS44C256-10 fast-page-mode DRAM (tRC 190 ns, tPC 55 ns)

memory:
  part: tms44c256-10         # the chip the banks are built of (models/parts/; docs/cost.md): TI TMS44C256-10, the DRAM above
  kind: page_dram        # fast-page-mode DRAM: open-row hits at page_hit_ns, misses at cycle_ns
  cycle_ns: 190          # ns; tRC, random read cycle of the TMS44C256-10 (data sheet)
  access_ns: 100         # ns; tRAC, access time from RAS low, TMS44C256-10 (data sheet)
  page_hit_ns: 55        # ns; tPC, page-mode read cycle, TMS44C256-10 (data sheet)
  row_voxels: 512        # voxels per DRAM row: 512 columns x 4 bits, two chips per voxel
  refresh_interval_ns: 15625  # ns; 512 refresh cycles in 8 ms (data sheet): 8 ms / 512
  refresh_ns: 190        # ns; one CAS-before-RAS refresh cycle takes a read cycle, tRC
