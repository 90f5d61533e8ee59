# The paper's machine as its register-transfer twin builds it on a Lattice ECP5 (LFE5U-85F):
# n = 16 (the largest that one LFE5U-85F holds), a 64 x 64 screen, the fixed-point datapath of
# docs/rtl.md, in the paper's regime: a memory slower than the logic, the PVM the bottleneck,
# one ray per memory cycle.  `dse simulate models/akashi92-ecp5.yaml` and
# `dse rtl models/akashi92-ecp5.yaml --out DIR` agree to the clock (with any --set the twin
# accepts).  Keys not set here are the paper's (models/akashi92.yaml).
schema_version: 1
name: akashi92-ecp5
description: Akashi et al.'s machine as the RTL twin on an ECP5 at 20 MHz, 16^3, 64x64, the paper's 100 ns memory

volume:
  n: 16                  # voxels per edge: the largest twin one LFE5U-85F holds; at n = 32 its
                         # 193 DSP blocks exceed the device's 156 (reports/rtl/n32.json,
                         # python -m dse.bench.rtl; docs/rtl.md)

screen:
  width: 64              # pixels: the largest screen dse rtl simulates
  height: 64             # pixels

rtl:
  clock_ns: 50           # 20 MHz: met by this file's own design (retimed, below) at every
                         # placer seed: 23.53, 24.14, 22.06 MHz routed, median 23.53
                         # (reports/rtl/akashi92-ecp5.json synth.seeds: python -m
                         # dse.bench.rtl --ecp5; docs/rtl.md).  The next faster clock that
                         # keeps the paper's 100 ns memory whole clocks, 33.3 ns (3 clocks),
                         # needs 30 MHz: above every seed
  retimed: true          # built for its clock (docs/rtl.md, "Retimed"): the RDP's cross
                         # products a stage apart, a buffer before its sequencer, a constant
                         # ready from the units that take an item every clock; the frame is
                         # unchanged.  Built plain the same design routed at 19.18, 18.69 and
                         # 18.04 MHz, below this clock (reports/rtl/akashi92-ecp5-plain.json)

memory:
  part: null             # null: the banks are the FPGA's block RAMs, costed with the logic
                         # (logic.part; docs/cost.md)
  cycle_ns: 100          # 2 clocks: the paper's 100 ns memory (paper: 100 ns memory access),
                         # realised by wait states in the twin's bank controllers
  access_ns: 100         # the paper's one 100 ns figure (the twin delivers a read at the end
                         # of its cycle)

rdp:
  cull_mode: spans       # the model's default (docs/machine-model.md, "The RDP's culling")
  order: scanline        # pixels row by row, as the twin visits them (docs/rtl.md)
  pixel_test_ns: 50      # 1 clock: the paper's 50 ns assumption (models/akashi92.yaml); the
                         # twin's pipelined test takes one pixel a clock
  span_setup_ns: 100     # 2 clocks: models/akashi92.yaml's assumption; the twin's minimum
  ray_setup_ns: 50       # 1 clock: models/akashi92.yaml's assumption (half a memory cycle)
  setup_bits: 16         # fraction bits of the fixed-point ray set-up (docs/rtl.md)

lut:
  latency_ns: 50         # 1 clock: one synchronous table read in block RAM (assumption: the
                         # paper's 35 ns SRAM rounded up to the twin's clock)
  pipeline_stages: 1     # one register
  delta_d_levels: 4      # Delta-d tables per LUT (the twin's default)
  output_bits: 8         # bits of K and alpha' (the twin's default)

vcp:
  node_latency_ns: 50    # 1 clock per tree level: the twin's node (assumption: the paper's
                         # 80 ns "one multiply-add" done in one 50 ns clock, as the twin does)
  node_pipeline_stages: 1  # register stages per level
  datapath_bits: 8       # bits of K and alpha in the nodes (the twin's default)

sp:
  pixel_ns: 50           # 1 clock: models/akashi92.yaml's 50 ns assumption

logic:
  part: lfe5u-85f        # the FPGA the twin is synthesised for (dse/rtl/synth.py; models/parts/lfe5u-85f.yaml)
