# A close oblique view of a smaller 256 x 256 x 128 volume: many rays miss it.
schema_version: 1
name: close-oblique
description: oblique perspective view of a flat 256x256x128 volume
camera:
  eye: [700, -300, 420]
  look_at: [128, 128, 64]
  up: [0, 0, 1]
  fov_deg: 40
  projection: perspective
volume:
  dims: [256, 256, 128]
