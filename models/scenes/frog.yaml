# The frog tissue-label scan shipped with pyvista (examples/frog_tissues.vti: 500 x 470
# x 136 points, uint8 labels 0 ... 29, one array "MetaImage").  The path form
# "pyvista-examples:NAME" names a file in pyvista's examples package folder.  The file's
# z spacing (1.5) is not used: the machine's voxels are unit cubes, so the frog appears
# flattened to 136 voxels in z.  Labels are categories, so the discrete model suits them.
schema_version: 1
name: frog
description: pyvista's frog tissue labels (500x470x136), oblique view from above
camera:
  eye: [640, -260, 480]
  look_at: [249.5, 234.5, 67.5]
  up: [0, 0, 1]
  fov_deg: 36
  projection: perspective
volume:
  path: pyvista-examples:frog_tissues.vti
  array: MetaImage      # uint8 labels, used as they are (no window)
transfer:
  color:
    - [0, 0.0, 0.0, 0.0]
    - [1, 0.9, 0.6, 0.5]
    - [10, 0.8, 0.2, 0.2]
    - [13, 0.9, 0.8, 0.6]
    - [15, 0.5, 0.3, 0.8]
    - [29, 1.0, 1.0, 0.4]
  opacity:
    - [0, 0.0]
    - [1, 0.04]
    - [29, 0.08]
  model: value
  k_mode: translucent
