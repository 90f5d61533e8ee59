# Gaussian blobs in a 16^3 volume, seen obliquely in perspective from below: rays of
# every principal axis and both signs, for the register-transfer twin (dse rtl).
# A volume that fills a 16-plane machine (volume.n = 16), so its banks are the size of
# an n = 16 machine's (python -m dse.bench.rtl synthesises it at n = 16).
schema_version: 1
name: rtl-blobs16
description: 16^3 sum of 3 Gaussian blobs (seed 2), oblique perspective from below, for dse rtl
camera:
  eye: [-28, 44, -18]
  look_at: [7.5, 7.5, 7.5]
  up: [0, 0, 1]
  fov_deg: 40
  projection: perspective
volume:
  synthetic: blobs
  size: 16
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
