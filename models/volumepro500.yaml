# Peer: a VolumePro 500-like machine (Pfister et al., 1999), modelled in this framework.
# Published (Pfister, Hardenbergh, Knittel, Lauer, Seiler, "The VolumePro Real-Time Ray-Casting System", Proc. SIGGRAPH 99, pp. 251-260; abstract p. 251): 256^3 x 12-bit at about 30 frames/s, more
# than 500 M samples/s, parallel projection only, 4 pipelines at 125 MHz, one sample per
# voxel, no early ray termination or space leaping.
# Modelled as: object order (rdp.dispatch: beams, one beam per voxel column along the view's
# principal axis; the base-plane image is warped to the screen by the host's texture
# hardware, outside this model), a skewed volume memory of 4 modules (one per pipeline,
# conflict-free for beams, so a 256-voxel beam takes ceil(256 / 4) = 64 clocks), every unit
# at one 125 MHz clock per beam or less. The frame rate follows from the mechanism; nothing
# here is fitted to the published figure. Use it with a parallel scene
# (models/scenes/parallel-256.yaml).
# Inputs (published figures the model takes): 256^3 voxels, 4 pipelines, 125 MHz. Predicts:
# 30 frames/s and 500 M samples/s, both already determined by the inputs (256^3 / (4 x 125 MHz)
# = 33.6 ms), so they are consistency checks; no out-of-sample figure (docs/variants.md).
schema_version: 1
name: volumepro500
description: VolumePro 500-like - 4 pipelines at 125 MHz, 256^3, skewed memory, beam order

volume:
  n: 256                 # voxels per edge (Pfister et al. 1999: 256^3, seen)
  voxel_bytes: 2         # 12-bit voxels stored in 16 bits (Pfister et al. 1999: 12-bit, seen; 16-bit words assumed)
memory:
  part: is61wv12816dbll-8    # the chip the modules are built of (models/parts/; docs/cost.md): ISSI 128K x 16 SRAM, 8 ns, of today (assumption: the product's own memory is not costed as built)
  cycle_ns: 8            # ns; one voxel per module per 125 MHz clock (Pfister et al. 1999: 125 MHz)
  organisation: skewed   # one copy across the pipelines' modules, beams conflict-free (assumption)
  copies: 1              # the volume is stored once
vmu:
  nodes: 4               # memory modules / pipelines (Pfister et al. 1999: 4 pipelines)
  interpolation: continuous  # trilinear samples, interpolated in the pipelines (timed as beams)
pvm:
  count: 1               # the 4 pipelines share one volume memory (they are the 4 nodes)
rdp:
  dispatch: beams        # object order: every voxel read once per frame (Pfister et al. 1999: one sample per voxel)
  ray_setup_ns: 8        # ns per beam set-up, one clock (assumption)
lut:
  latency_ns: 8          # ns, one clock per classification (assumption)
vcp:
  node_latency_ns: 8     # ns, one clock per compositing step (assumption)
sp:
  pixel_ns: 8            # ns per base-plane pixel store, one clock (assumption)
