# A translucent ball in a 64^3 volume, seen obliquely in perspective: the smallest
# scene with voxels (renders in well under a second on any machine model with n >= 64).
schema_version: 1
name: sphere
description: 64^3 ball (radius 22 voxels, 2-voxel edge ramp), oblique perspective view
camera:
  eye: [190, -120, 110]
  look_at: [31.5, 31.5, 31.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  synthetic: sphere
  size: 64
  params:
    radius: 22          # voxels
    edge_width: 2.0     # voxels over which the value falls from 255 to 0
    inside: 255
    outside: 0
transfer:
  color:                # [voxel value, r, g, b], linear RGB
    - [0, 0.0, 0.0, 0.0]
    - [128, 1.0, 0.5, 0.2]
    - [255, 1.0, 0.9, 0.7]
  opacity:              # [voxel value, opacity per unit distance (one voxel)]
    - [0, 0.0]
    - [64, 0.0]
    - [255, 0.06]
  model: value
  k_mode: translucent
