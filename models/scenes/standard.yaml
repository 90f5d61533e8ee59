# The standard view, written out for n = 512 (the built-in default when no scene is given):
# eye = centre + 3.2 n * normalize(1, -0.75, 0.5), looking at the centre, z up, 30 degrees.
schema_version: 1
name: standard-512
description: oblique perspective view of the whole 512^3 volume
camera:
  eye: [1472.472968, -657.229726, 863.986484]
  look_at: [255.5, 255.5, 255.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  dims: [512, 512, 512]
