# The tier benchmark: 14 design points on the paper's 512 x 512 standard view
#
# Design points of the tier benchmark (dse bench); every tier runs on every point
# and is compared with the event tier.  design: zip, so point p takes the p-th value of
# every axis; the points, in order:
#    0  the paper's machine, standard view
#    1  no culling: the full 512 x 512 screen
#    2  bursty RDP: 40 ns per pixel test
#    3  bursty RDP, one-ray FIFO, slow VCP
#    4  DRAM refresh, 200 ns every 15.6 us
#    5  refresh behind a fast memory, slow VCP
#    6  continuous model (4 reads) with refresh
#    7  contention: slow SP, one-ray FIFOs
#    8  pipelined slow VCP before a slow SP
#    9  3 frames, 5 ms filter, one screen memory
#   10  3 frames, 20 ms filter, two screen memories
#   11  3 frames, broadcast reload overlapped, 10 GB/s
#   12  3 frames, 3-copy reload after each frame, 100 GB/s
#   13  2 frames: bursty RDP, refresh and a 1 ms filter
# The points with a pixel test cull by testing pixels (rdp.cull_mode: pixels); the others
# by spans, the default.  Keys not listed keep the values of models/akashi92.yaml.
schema_version: 1
name: tiers
description: fidelity tiers against the event model, 14 points
model: ../../models/akashi92.yaml
scenes: [standard]
design: zip
fidelity: event
outputs: [timing]
axes:
  rdp.culling:                [true, false, true, true, true, true, true, true, true, true, true, true, true, true]
  rdp.cull_mode:              [spans, spans, pixels, pixels, spans, spans, spans, pixels, spans, spans, spans, spans, spans, pixels]
  rdp.pixel_test_ns:          [50.0, 50.0, 40.0, 20.0, 50.0, 50.0, 50.0, 5.0, 50.0, 50.0, 50.0, 50.0, 50.0, 20.0]
  vcp.node_latency_ns:        [80.0, 80.0, 80.0, 120.0, 80.0, 120.0, 80.0, 80.0, 250.0, 80.0, 80.0, 80.0, 80.0, 80.0]
  vcp.node_pipeline_stages:   [1, 1, 1, 1, 1, 1, 1, 1, 3, 1, 1, 1, 1, 1]
  fifo.rdp_pvm:               [4, 4, 4, 1, 4, 4, 4, 1, 4, 4, 4, 4, 4, 4]
  fifo.pvm_lut:               [4, 4, 4, 4, 4, 4, 4, 1, 4, 4, 4, 4, 4, 4]
  fifo.lut_vcp:               [4, 4, 4, 4, 4, 4, 4, 1, 1, 4, 4, 4, 4, 4]
  fifo.vcp_sp:                [4, 4, 4, 4, 4, 4, 4, 1, 1, 4, 4, 4, 4, 4]
  memory.cycle_ns:            [100.0, 100.0, 100.0, 100.0, 100.0, 50.0, 100.0, 25.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]
  memory.refresh_interval_ns: [0.0, 0.0, 0.0, 0.0, 15600.0, 4000.0, 15600.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 15600.0]
  memory.refresh_ns:          [0.0, 0.0, 0.0, 0.0, 200.0, 200.0, 400.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 200.0]
  vmu.interpolation:          [discrete, discrete, discrete, discrete, discrete, discrete, continuous, discrete, discrete, discrete, discrete, discrete, discrete, discrete]
  sp.pixel_ns:                [50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 140.0, 120.0, 50.0, 50.0, 50.0, 50.0, 50.0]
  run.frames:                 [1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 3, 3, 3, 2]
  sp.frame_filter_ns:         [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0e+6, 2.0e+7, 0.0, 0.0, 1.0e+6]
  sp.double_buffer:           [false, false, false, false, false, false, false, false, false, false, true, false, false, false]
  host.reload_per_frame:      [false, false, false, false, false, false, false, false, false, false, false, true, true, false]
  host.broadcast:             [false, false, false, false, false, false, false, false, false, false, false, true, false, false]
  host.overlap:               [false, false, false, false, false, false, false, false, false, false, false, true, false, false]
  host.link_mb_per_s:         [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10000.0, 1.0e+5, 10.0]
