# Parallel projection of a 256^3 volume (dimensions only: enough for timing), seen obliquely;
# the principal axis of the view is x. For the VolumePro-like peer (models/volumepro500.yaml),
# which renders parallel projections only.
schema_version: 1
name: parallel-256
description: oblique parallel view of a 256^3 volume (timing only)
camera:
  eye: [1100, -500, 700]
  look_at: [127.5, 127.5, 127.5]
  up: [0, 0, 1]
  projection: parallel
  parallel_scale: 230    # half the screen height in voxels: the whole volume fits
volume:
  dims: [256, 256, 256]
