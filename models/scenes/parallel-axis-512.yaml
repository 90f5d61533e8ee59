# Parallel projection straight along +x onto a 512^3 volume: on a 512 x 512 screen every
# pixel's ray runs along one row of voxel centres (y = 511 - column, z = 511 - row). Every ray
# is axis-parallel, so a skewed memory reads it without a bank conflict.
schema_version: 1
name: parallel-axis-512
description: axis-parallel parallel view along +x of a 512^3 volume (timing only)
camera:
  eye: [-1000, 255.5, 255.5]
  look_at: [255.5, 255.5, 255.5]
  up: [0, 0, 1]
  projection: parallel
  parallel_scale: 256    # half the screen height in voxels: the 512 rows of the volume
volume:
  dims: [512, 512, 512]
