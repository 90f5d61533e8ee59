# The same variants and peers at the paper's scale (timing only: dimensions-only scenes of
# 512^3, and a 256 x 256 x 128 close-up), exact tier. A variant whose volume memory is
# smaller than a scene's volume is dropped for that scene by the constraint.
#   dse sweep sweeps/variants-512.yaml    results in out/variants-512/results.sqlite (~1 min)
# Columns as in sweeps/variants.yaml (tests/sweep/test_shipped_sweeps.py checks both files).
schema_version: 1
name: variants-512
description: architectural variants and peers on 512^3 scenes (timing only)
model: ../models/akashi92.yaml
scenes:
  - ../models/scenes/standard.yaml          # 512^3, the standard oblique perspective view
  - ../models/scenes/axis-front.yaml        # 512^3, perspective along y (rays near-axial)
  - ../models/scenes/parallel-axis-512.yaml # 512^3, parallel along x (axis-parallel rays)
  - ../models/scenes/close-oblique.yaml     # 256 x 256 x 128 close up
design: zip
axes:
  name: [akashi92, akashi92-skewed, akashi92-continuous, akashi92-split-banks, akashi92-128-prototype, akashi92-256-32nodes, akashi92-2pvm, akashi92-4pvm, akashi92-4pvm-4rdp, akashi92-vcp4, akashi92-vcp-pipelined, akashi92-timevarying, akashi92-timevarying-broadcast, akashi92-timevarying-double, tech-dram190, tech-sram10, tech-wide, volumepro500, cube4-teramac, cube3, volumepro1000, akashi92-dram]
  volume.n: [512, 512, 512, 512, 128, 256, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 256, 128, 512, 512, 512]
  volume.voxel_bytes: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 1, 2, 2, 1]
  memory.cycle_ns: [100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 190, 10, 2, 8, 1041.667, 127, 8, 190]
  memory.organisation: [triplicated, skewed, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, triplicated, skewed, skewed, skewed, skewed, triplicated]
  memory.copies: [3, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 1, 1, 1, 1, 3]
  vmu.nodes: [null, null, null, null, 128, 32, null, null, null, null, null, null, null, null, null, null, null, 4, 4, 512, 8, null]
  vmu.interpolation: [discrete, discrete, continuous, continuous, discrete, discrete, discrete, discrete, discrete, discrete, discrete, discrete, discrete, discrete, discrete, discrete, continuous, continuous, continuous, discrete, continuous, discrete]
  vmu.split_banks: [false, false, false, true, false, false, false, false, false, false, false, false, false, false, false, false, true, false, false, false, false, false]
  pvm.count: [1, 1, 1, 1, 1, 1, 2, 4, 4, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  rdp.count: [1, 1, 1, 1, 1, 1, 1, 1, 4, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  rdp.dispatch: [pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, pixels, beams, beams, beams, beams, pixels]
  rdp.ray_setup_ns: [50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 2, 8, 1041.667, 50, 8, 50]
  lut.latency_ns: [35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 35, 4, 8, 1041.667, 35, 8, 35]
  lut.pipeline_stages: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 1, 1, 1, 1, 1]
  vcp.arity: [2, 2, 2, 2, 2, 2, 2, 2, 2, 4, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2]
  vcp.node_latency_ns: [80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 80, 4, 8, 1041.667, 80, 8, 80]
  vcp.node_pipeline_stages: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 4, 1, 1, 1, 1, 1, 2, 1, 1, 1, 1, 1]
  sp.pixel_ns: [50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 50, 2, 8, 1041.667, 50, 8, 50]
  host.reload_per_frame: [false, false, false, false, false, false, false, false, false, false, false, true, true, true, false, false, false, false, false, false, false, false]
  host.broadcast: [false, false, false, false, false, false, false, false, false, false, false, false, true, true, false, false, false, false, false, false, false, false]
  host.overlap: [false, false, false, false, false, false, false, false, false, false, false, false, false, true, false, false, false, false, false, false, false, false]
  run.frames: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 3, 3, 1, 1, 1, 1, 1, 1, 1, 1]
  memory.kind: [sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, sram, page_dram]
  memory.access_ns: [null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, null, 100]
  memory.page_hit_ns: [55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55, 55]
  memory.row_voxels: [512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512, 512]
  memory.refresh_interval_ns: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 15625]
  memory.part: [hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, hm628128-10, is61wv12816dbll-10, qdr4-72m-x36-1066, is61wv12816dbll-8, hm628128-10, hm628128-10, is61wv12816dbll-8, tms44c256-10]
  memory.refresh_ns: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 190]
constraints:
  - max(scene.nx, scene.ny, scene.nz) <= volume.n
fidelity: auto
outputs: [timing]
