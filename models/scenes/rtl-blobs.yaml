# Gaussian blobs in a small volume, seen obliquely in perspective from below: rays of
# every principal axis and both signs, for the register-transfer twin (dse rtl).
# Its size (8) fits every machine dse rtl builds (volume.n >= 8); larger machines
# sample the planes beyond it, which read 0.
schema_version: 1
name: rtl-blobs
description: 8^3 sum of 3 Gaussian blobs (seed 2), oblique perspective from below, for dse rtl
camera:
  eye: [-14, 22, -9]
  look_at: [3.5, 3.5, 3.5]
  up: [0, 0, 1]
  fov_deg: 40
  projection: perspective
volume:
  synthetic: blobs
  size: 8
  params:
    count: 3
    seed: 2
    sigma_min: 0.1
    sigma_max: 0.25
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
    - [120, 0.2]
    - [255, 0.6]
  model: value
  k_mode: translucent
