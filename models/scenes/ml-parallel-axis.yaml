# Marschner and Lobb's test signal on a 64^3 grid, seen straight along +x in parallel
# projection: every ray is axis-parallel (conflict-free in a skewed memory), and the image
# can be compared with the reference renderer.
schema_version: 1
name: ml-parallel-axis
description: Marschner-Lobb 64^3, axis-parallel parallel view along +x
camera:
  eye: [-200, 31.5, 31.5]
  look_at: [31.5, 31.5, 31.5]
  up: [0, 0, 1]
  projection: parallel
  parallel_scale: 32     # half the screen height in voxels: the 64 rows of the volume
volume:
  synthetic: marschner-lobb
  size: 64
  params:
    f_m: 6.0            # modulation frequency (Marschner and Lobb 1994)
    alpha: 0.25         # modulation amplitude
transfer:
  color:
    - [0, 0.1, 0.2, 0.6]
    - [128, 0.9, 0.8, 0.3]
    - [255, 1.0, 1.0, 1.0]
  opacity:             # a band around rho = 0.5 (value 128): the signal's iso-shell
    - [0, 0.0]
    - [104, 0.0]
    - [128, 0.3]
    - [152, 0.0]
    - [255, 0.0]
  model: value
  k_mode: translucent
