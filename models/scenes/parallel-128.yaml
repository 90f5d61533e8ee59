# Parallel projection of a 128^3 volume (dimensions only), seen obliquely; principal axis x.
# For the Cube-4 Teramac prototype (models/cube4-teramac.yaml).
schema_version: 1
name: parallel-128
description: oblique parallel view of a 128^3 volume (timing only)
camera:
  eye: [550, -250, 350]
  look_at: [63.5, 63.5, 63.5]
  up: [0, 0, 1]
  projection: parallel
  parallel_scale: 115    # half the screen height in voxels: the whole volume fits
volume:
  dims: [128, 128, 128]
