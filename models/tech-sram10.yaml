# Technology: the paper's machine on a fast SRAM of about 10 ns. The other units keep the
# base model's times (they are assumptions too), so the memory stops being the bottleneck:
# the VCP nodes (80 ns, not pipelined) limit next.
schema_version: 1
name: tech-sram10
description: akashi92 on 10 ns SRAM (the other units as in the base model)

memory:
  part: is61wv12816dbll-10   # the chip the banks are built of (models/parts/; docs/cost.md): ISSI 128K x 16 SRAM, 10 ns, of today
  cycle_ns: 10           # ns; fast SRAM (assumption: SRAM of the era 12-35 ns; about 10 ns later)
