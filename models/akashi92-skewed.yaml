# Variant: the paper's machine with a Cube-style skewed memory instead of triplicated planes.
# The volume is stored once (n^3 bytes instead of 3 n^3); voxel (x, y, z) lives in module
# (x + y + z) mod n. An axis-parallel ray reads its n voxels from n different modules in one
# cycle; an oblique ray costs as many cycles as its busiest module (dse/machine/skew.py).
# Everything not listed here is the paper's machine (models/akashi92.yaml).
schema_version: 1
name: akashi92-skewed
description: akashi92 with one skewed copy of the volume (Kaufman's Cube) instead of three

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
  organisation: skewed   # Cube (Kaufman, Bakalash): module (x + y + z) mod n (Kaufman, Bakalash, "Memory and processing architecture for 3D voxel-based imagery", IEEE CG&A 8(6), 1988)
  copies: 1              # copies of the volume: the skewed memory stores it once (n^3 bytes)
