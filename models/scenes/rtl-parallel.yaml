# A 4^3 volume of blobs in parallel projection, premultiplied colour: a parallel view
# for the register-transfer twin (dse rtl); fits every machine it builds (n >= 4).
schema_version: 1
name: rtl-parallel
description: 4^3 blobs (seed 5), parallel projection along a skew direction, premultiplied K
camera:
  eye: [12, 9, 7]
  look_at: [1.5, 1.5, 1.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: parallel
  parallel_scale: 4.0
volume:
  synthetic: blobs
  size: 4
  params:
    count: 2
    seed: 5
    sigma_min: 0.2
    sigma_max: 0.4
    peak: 255
transfer:
  color:
    - [0, 0.0, 0.0, 0.0]
    - [100, 0.9, 0.3, 0.1]
    - [255, 0.2, 0.8, 1.0]
  opacity:
    - [0, 0.0]
    - [20, 0.0]
    - [255, 0.5]
  model: value
  k_mode: premultiplied
