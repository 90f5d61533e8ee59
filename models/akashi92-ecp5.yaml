# The machine as its register-transfer twin builds it on a Lattice ECP5 (LFE5U-85F):
# n = 32 (the largest the twin builds), a 64 x 64 screen, the fixed-point datapath of
# docs/rtl.md, and every unit time = the RTL's clocks per unit (dse rtl ... --json,
# unit_cycles) x one clock at the Fmax after placement, estimated by nextpnr-ecp5 (25.76 MHz at n = 4: python -m dse.bench.rtl (reports/rtl/n4.json: dse rtl ... --synth at n = 4)).
# One clock = 38.82 ns. Keys not set here are the paper's (models/akashi92.yaml).
schema_version: 1
name: akashi92-ecp5
description: Akashi et al.'s machine as the RTL twin on an ECP5, 32^3, 64x64, unit times from RTL clocks

volume:
  n: 32                  # voxels per edge: the largest machine dse rtl builds (docs/rtl.md)

screen:
  width: 64              # pixels: the largest screen dse rtl simulates
  height: 64             # pixels

memory:
  cycle_ns: 38.82          # 1 clock: the banks are synchronous block RAMs (unit_cycles.pvm)

rdp:
  cull_mode: pixels        # the twin's RDP tests every pixel in scanline order (docs/rtl.md)
  order: scanline         # pixels row by row, as the twin visits them (docs/rtl.md)
  pixel_test_ns: 349.38    # 9 clocks a pixel at setup_bits 16 (unit_cycles.rdp.pixel_test)
  ray_setup_ns: 38.82      # 1 clock to hand a ray to the FIFO (unit_cycles.rdp.ray_setup)
  setup_bits: 16         # fraction bits of the fixed-point ray set-up (docs/rtl.md)

lut:
  latency_ns: 38.82        # 1 clock: one synchronous table read (unit_cycles.lut)
  pipeline_stages: 1     # one register (unit_cycles.lut: interval = latency)
  delta_d_levels: 4      # Delta-d tables per LUT (the twin's default)
  output_bits: 8         # bits of K and alpha' (the twin's default)

vcp:
  node_latency_ns: 38.82   # 1 clock per tree level (unit_cycles.vcp: latency = levels)
  node_pipeline_stages: 1  # one register stage per level
  datapath_bits: 8       # bits of K and alpha in the nodes (the twin's default)

sp:
  pixel_ns: 38.82          # 1 clock: the pixel is written the clock after it arrives (unit_cycles.sp)
