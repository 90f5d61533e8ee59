# The machine as its register-transfer twin builds it on a Lattice ECP5 (LFE5U-85F):
# n = 32 (the largest the twin builds), a 64 x 64 screen, the fixed-point datapath of
# docs/rtl.md, the RDP testing every pixel in scanline order, and every unit time = the
# RTL's clocks per unit (reports/rtl/n32.json, unit_cycles: dse rtl models/akashi92.yaml --scene models/scenes/rtl-sphere.yaml --set volume.n=32 --set screen.width=32 --set screen.height=32 --set rdp.cull_mode=pixels --set rdp.order=scanline --out DIR --synth)
# x one clock at the routed Fmax of n = 32 with its multipliers in LUTs (synth_ecp5 -nodsp: as built it needs 224 DSP blocks, the device has 156), 20.77 MHz (reports/rtl/n32.json, synth_nodsp.fmax_mhz: python -m dse.bench.rtl --synth-only --nodsp --n 32).
# One clock = 48.15 ns. Keys not set here are the paper's (models/akashi92.yaml).
# Written by python -m dse.bench.rtl --ecp5-model (do not edit by hand).
schema_version: 1
name: akashi92-ecp5
description: Akashi et al.'s machine as the RTL twin on an ECP5, 32^3, 64x64, unit times from RTL clocks

volume:
  n: 32                  # voxels per edge: the largest machine dse rtl builds (docs/rtl.md)

screen:
  width: 64              # pixels: the largest screen dse rtl simulates
  height: 64             # pixels

memory:
  part: null                 # null: the banks are the FPGA's block RAMs, costed with the logic (logic.part; docs/cost.md)
  cycle_ns: 48.15          # 1 clock: the banks are synchronous block RAMs (unit_cycles.pvm)

rdp:
  cull_mode: pixels        # the twin's RDP tests every pixel (as the committed runs, docs/rtl.md)
  order: scanline         # pixels row by row, as the twin visits them (docs/rtl.md)
  pixel_test_ns: 433.35    # 9 clocks a pixel at setup_bits 16 (unit_cycles.rdp.pixel_test)
  ray_setup_ns: 48.15      # 1 clock to hand a ray to the FIFO (unit_cycles.rdp.ray_setup)
  setup_bits: 16         # fraction bits of the fixed-point ray set-up (docs/rtl.md)

lut:
  latency_ns: 48.15        # 1 clock: one synchronous table read (unit_cycles.lut)
  pipeline_stages: 1     # one register (unit_cycles.lut: interval = latency)
  delta_d_levels: 4      # Delta-d tables per LUT (the twin's default)
  output_bits: 8         # bits of K and alpha' (the twin's default)

vcp:
  node_latency_ns: 48.15   # 1 clock per tree level (unit_cycles.vcp: latency = levels)
  node_pipeline_stages: 1  # register stages per level
  datapath_bits: 8       # bits of K and alpha in the nodes (the twin's default)

sp:
  pixel_ns: 48.15          # 1 clock: the pixel is written the clock after it arrives (unit_cycles.sp)

logic:
  part: lfe5u-85f        # the FPGA the twin is synthesised for (dse/rtl/synth.py; models/parts/lfe5u-85f.yaml)
