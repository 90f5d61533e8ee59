# Variant: VCP nodes pipelined internally in 4 stages: the tree accepts a ray every 20 ns
# (instead of 80 ns); its latency stays 9 x 80 ns.
schema_version: 1
name: akashi92-vcp-pipelined
description: akashi92 with 4-stage pipelined VCP nodes (a ray every 20 ns)

vcp:
  node_pipeline_stages: 4  # internal stages per VCP node (variant; assumption in the base: 1)

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
