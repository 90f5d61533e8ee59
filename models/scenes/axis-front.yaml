# Looking straight down the y axis at a 512^3 volume: every ray's principal axis is y.
schema_version: 1
name: axis-front
description: axis-aligned perspective view of the 512^3 volume from -y
camera:
  eye: [255.5, -1200, 255.5]
  look_at: [255.5, 255.5, 255.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  dims: [512, 512, 512]
