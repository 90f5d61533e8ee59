# A 32^3 ball in oblique perspective: small enough for the register-transfer twin
# (dse rtl, docs/rtl.md); the machine's volume.n must be at least 32.
schema_version: 1
name: rtl-sphere
description: 32^3 ball (radius 11 voxels), oblique perspective view, for dse rtl
camera:
  eye: [95, -60, 55]
  look_at: [15.5, 15.5, 15.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  synthetic: sphere
  size: 32
  params:
    radius: 11
    edge_width: 2.0
    inside: 255
    outside: 0
transfer:
  color:
    - [0, 0.0, 0.0, 0.0]
    - [128, 1.0, 0.5, 0.2]
    - [255, 1.0, 0.9, 0.7]
  opacity:
    - [0, 0.0]
    - [64, 0.0]
    - [255, 0.15]
  model: value
  k_mode: translucent
