# The quick tier benchmark (dse bench --quick): 6 of the 14 points of tiers.yaml
#
# Design points of the tier benchmark (dse bench); every tier runs on every point
# and is compared with the event tier.  design: zip, so point p takes the p-th value of
# every axis; the points, in order:
#    0  the paper's machine, standard view
#    1  bursty RDP: 40 ns per pixel test
#    2  DRAM refresh, 200 ns every 15.6 us
#    3  contention: slow SP, one-ray FIFOs
#    4  3 frames, 5 ms filter, one screen memory
#    5  3 frames, broadcast reload overlapped, 10 GB/s
# The points with a pixel test cull by testing pixels (rdp.cull_mode: pixels); the others
# by spans, the default.  Keys not listed keep the values of models/akashi92.yaml.
schema_version: 1
name: quick
description: fidelity tiers against the event model, 6 points
model: ../../models/akashi92.yaml
scenes: [standard]
design: zip
fidelity: event
outputs: [timing]
axes:
  rdp.cull_mode:              [spans, pixels, spans, pixels, spans, spans]
  rdp.pixel_test_ns:          [50.0, 40.0, 50.0, 5.0, 50.0, 50.0]
  fifo.rdp_pvm:               [4, 4, 4, 1, 4, 4]
  fifo.pvm_lut:               [4, 4, 4, 1, 4, 4]
  fifo.lut_vcp:               [4, 4, 4, 1, 4, 4]
  fifo.vcp_sp:                [4, 4, 4, 1, 4, 4]
  memory.cycle_ns:            [100.0, 100.0, 100.0, 25.0, 100.0, 100.0]
  memory.refresh_interval_ns: [0.0, 0.0, 15600.0, 0.0, 0.0, 0.0]
  memory.refresh_ns:          [0.0, 0.0, 200.0, 0.0, 0.0, 0.0]
  sp.pixel_ns:                [50.0, 50.0, 50.0, 140.0, 50.0, 50.0]
  run.frames:                 [1, 1, 1, 1, 3, 3]
  sp.frame_filter_ns:         [0.0, 0.0, 0.0, 0.0, 5.0e+6, 0.0]
  host.reload_per_frame:      [false, false, false, false, false, true]
  host.broadcast:             [false, false, false, false, false, true]
  host.overlap:               [false, false, false, false, false, true]
  host.link_mb_per_s:         [10.0, 10.0, 10.0, 10.0, 10.0, 10000.0]
