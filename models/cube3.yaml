# Peer: Cube-3 (Kaufman et al.), a design target rather than a measured machine.
# Published (Pfister, Kaufman, Chiueh, "Cube-3: A Real-Time Architecture for
# High-Resolution Volume Visualization", Symp. Volume Visualization 1994, pp. 75-82): 512^3 x 16-bit at about 30 frames/s, one 512-voxel beam every
# ~127 ns (derived). Modelled as: beam order from a skewed memory of 512 modules (a whole
# beam conflict-free, one cycle), 127 ns per beam. The figure is derived from the same
# arithmetic, so this checks the mechanism (one cycle per beam), not an independent
# measurement.
# Inputs: 512^3 voxels, one 512-voxel beam per 127 ns (itself derived from the 30 frames/s
# target). Predicts: 30 frames/s, determined by the inputs (a consistency check); no
# out-of-sample figure (docs/variants.md).
schema_version: 1
name: cube3
description: Cube-3 design target - 512^3 x 16 bit, 512 skewed modules, a beam per 127 ns

volume:
  n: 512                 # voxels per edge (Pfister et al. 1994: 512^3, seen)
  voxel_bytes: 2         # 16-bit voxels (Pfister et al. 1994, seen)
memory:
  part: hm628128-10          # the chip the modules are built of (models/parts/; docs/cost.md): an SRAM of the era that meets the 127 ns cycle (assumption: Cube-3's chips are not named here)
  cycle_ns: 127          # ns per beam read (Pfister et al. 1994: ~127 ns per 512-voxel beam, derived)
  organisation: skewed   # Cube's skewed memory (Pfister et al. 1994, seen)
  copies: 1              # the volume is stored once
vmu:
  nodes: 512             # modules: n, so a beam is read in one cycle (Pfister et al. 1994, derived)
rdp:
  dispatch: beams        # object order, beam by beam
  ray_setup_ns: 50       # ns per beam (assumption: as the base model's ray set-up)
sp:
  pixel_ns: 50           # ns per base-plane pixel (assumption: as the base model)
