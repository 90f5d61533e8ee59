# Peer: the Cube-4 prototype on HP's Teramac custom computing machine (Kanus, Meissner,
# Strasser, Pfister, Kaufman et al., 1996-97), modelled in this framework.
# Published (Kanus et al., "Implementations of Cube-4 on the Teramac Custom Computing
# Machine", Computers & Graphics 21(2), 1997, pp. 199-208; abstract p. 199): 128^3 volume at a
# 0.96 MHz clock, 0.65 s per frame (about 3.36 voxels per clock, derived).
# Modelled as: Cube-4's slice-parallel beam order (rdp.dispatch: beams) from a skewed memory
# of p modules, one per pipeline: each 128-voxel beam takes ceil(128 / p) clocks, and the
# frame is 128^2 beams. The pipeline count is not in that abstract; assumption: p = 4 (the
# derived 3.36 voxels per clock is just under 4). Every other unit keeps up (one clock per
# beam). Nothing is fitted: the difference from the published 0.65 s is the model's error
# (docs/variants.md). Use it with models/scenes/parallel-128.yaml.
# Inputs: 128^3 voxels, 0.96 MHz clock (and the assumed 4 pipelines). Predicts: the frame
# time, which the inputs do not determine: the published 0.65 s is an out-of-sample figure
# (modelled 0.546 s, -16 %; docs/variants.md).
schema_version: 1
name: cube4-teramac
description: Cube-4 on Teramac - 128^3, 0.96 MHz, 4 pipelines, skewed memory, beam order

volume:
  n: 128                 # voxels per edge (Kanus et al. 1997: 128^3, seen)
  voxel_bytes: 1         # bytes per voxel (assumption: 8-bit data sets)
memory:
  part: hm628128-10          # the chip the modules are built of (models/parts/; docs/cost.md): an SRAM that meets the cycle (assumption: Teramac's memory is not costed as built)
  cycle_ns: 1041.667     # ns; one voxel per module per clock at 0.96 MHz (Kanus et al. 1997, seen)
  organisation: skewed   # Cube's skewed memory: (x + y + z) mod p (Kanus et al. 1997, seen)
  copies: 1              # the volume is stored once
vmu:
  nodes: 4               # memory modules = rendering pipelines (assumption: 4)
  interpolation: continuous  # trilinear, from the beams held in the pipelines (timed as beams)
rdp:
  dispatch: beams        # slice-parallel object order: every voxel read once per frame
  ray_setup_ns: 1041.667 # ns per beam, one clock (assumption)
lut:
  latency_ns: 1041.667   # ns, one clock (assumption)
vcp:
  node_latency_ns: 1041.667  # ns, one clock (assumption)
sp:
  pixel_ns: 1041.667     # ns per base-plane pixel, one clock (assumption)
