# Marschner and Lobb's (1994) test signal (f_M = 6, alpha = 0.25 on [-1, 1]^3) sampled
# on a 64^3 grid: a hard case for sampling and reconstruction, seen obliquely.
schema_version: 1
name: marschner-lobb
description: Marschner-Lobb signal on a 64^3 grid, oblique perspective view
camera:
  eye: [175, -110, 120]
  look_at: [31.5, 31.5, 31.5]
  up: [0, 0, 1]
  fov_deg: 30
  projection: perspective
volume:
  synthetic: marschner-lobb
  size: 64
  params:
    f_m: 6.0            # modulation frequency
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
