# The blobs scene with the front half cut away by a mask plane (the VMU's mask bits) and the
# SP's depth-gradient shading on: what the paper's cut-away views and SP filter look like.
schema_version: 1
name: blobs-cut
description: 128^3 Gaussian blobs, front half masked away, depth-gradient shading
camera:
  eye: [420, -260, 250]
  look_at: [63.5, 63.5, 63.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  synthetic: blobs
  size: 128
  params: {count: 6, seed: 1, sigma_min: 0.05, sigma_max: 0.15, peak: 255}
masks:
  - type: plane          # voxels on the side the normal points to read as 0
    point: [63.5, 63.5, 63.5]
    normal: [0.8, -0.5, 0.3]
transfer:
  color:
    - [0, 0.0, 0.0, 0.0]
    - [60, 0.2, 0.4, 1.0]
    - [140, 1.0, 0.6, 0.2]
    - [255, 1.0, 1.0, 1.0]
  opacity:
    - [0, 0.0]
    - [30, 0.0]
    - [100, 0.2]
    - [255, 0.6]
  model: value
  k_mode: translucent
sp:
  depth_shading: true
  ambient: 0.3
  light: [0.3, 0.4, 0.866]   # camera coordinates: right, up, towards the viewer
