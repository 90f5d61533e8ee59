# Peer: a VolumePro 1000-like machine (TeraRecon, 2001). Published (Wu, Bhatia, Lauer, Seiler, "Shear-Image Order Ray Casting
# Volume Rendering", I3D 2003, pp. 152-162): a pipeline rate
# of 10^9 samples/s; 512^3 gives about 7.45 frames/s before space skipping (derived).
# Modelled as: beam order from a skewed memory of 8 modules at 125 MHz (assumption: 8 x 125 M
# = 10^9 samples/s; the part count is not in that source), so the check is of the mechanism at
# that rate.
# Inputs: 10^9 samples/s (as 8 x 125 MHz, assumed), 512^3 voxels. Predicts: 7.45 frames/s,
# determined by the inputs (a consistency check); no out-of-sample figure (docs/variants.md).
schema_version: 1
name: volumepro1000
description: VolumePro 1000-like - 10^9 samples/s as 8 modules at 125 MHz, 512^3, beam order

volume:
  n: 512                 # voxels per edge (Wu et al. 2003: 512^3 example, derived)
  voxel_bytes: 2         # 12-bit voxels in 16-bit words (assumption)
memory:
  part: is61wv12816dbll-8    # the chip the modules are built of (models/parts/; docs/cost.md): ISSI 128K x 16 SRAM, 8 ns, of today (assumption: the product's own memory is not costed as built)
  cycle_ns: 8            # ns; 125 MHz (assumption)
  organisation: skewed   # one copy across the modules (assumption)
  copies: 1              # the volume is stored once
vmu:
  nodes: 8               # modules (assumption: 8 x 125 MHz = 10^9 samples/s, Wu et al. 2003)
  interpolation: continuous  # trilinear in the pipelines (timed as beams)
rdp:
  dispatch: beams        # object order
  ray_setup_ns: 8        # ns per beam, one clock (assumption)
lut:
  latency_ns: 8          # ns, one clock (assumption)
vcp:
  node_latency_ns: 8     # ns, one clock (assumption)
sp:
  pixel_ns: 8            # ns per base-plane pixel, one clock (assumption)
