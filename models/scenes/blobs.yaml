# Six Gaussian blobs in a 128^3 volume (seeded, so every run builds the same volume),
# seen obliquely in perspective through a two-colour translucent transfer function.
schema_version: 1
name: blobs
description: 128^3 sum of 6 Gaussian blobs (seed 1), oblique perspective view
camera:
  eye: [420, -260, 250]
  look_at: [63.5, 63.5, 63.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  synthetic: blobs
  size: 128
  params:
    count: 6
    seed: 1             # seed of the generator that places the blobs
    sigma_min: 0.05     # blob sigma, as a fraction of the edge (128 voxels)
    sigma_max: 0.15
    peak: 255
transfer:
  color:
    - [0, 0.0, 0.0, 0.0]
    - [60, 0.2, 0.4, 1.0]
    - [140, 1.0, 0.6, 0.2]
    - [255, 1.0, 1.0, 1.0]
  opacity:
    - [0, 0.0]
    - [30, 0.0]
    - [120, 0.03]
    - [255, 0.2]
  model: value
  k_mode: translucent
