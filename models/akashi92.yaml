# The ray-casting machine of Akashi, Kitasuka, Susukita, Mori, Nakashima and Tomita
# (Kyoto University, early 1990s), as the paper describes it.
# Every value is either from the paper ("paper") or a documented assumption where the
# paper is silent ("assumption"; the reasons are in docs/machine-model.md).
# Units are in the key names. These values are also the built-in defaults.
schema_version: 1
name: akashi92
description: Akashi et al.'s triplicated-memory ray-casting machine, 512^3, 512x512

volume:
  n: 512                 # voxels per edge of the volume memory (paper: n x n x n, n = 512)
  voxel_bytes: 1         # bytes per voxel (paper: 1-byte voxel values)

screen:
  width: 512             # pixels (paper: 512 x 512 screen)
  height: 512            # pixels (paper)

memory:
  cycle_ns: 100          # ns per memory cycle (paper: 100 ns memory access)
  copies: 3              # copies of the volume: X, Y and Z banks (paper: triplicated, 3 n^3 bytes)

vmu:
  nodes: null            # VMU nodes; null = volume.n (paper: n nodes, node i holds the
                         # planes x=i, y=i, z=i); fewer nodes serve ceil(n/nodes) planes each
  interpolation: discrete  # discrete | continuous (paper: both; discrete is the base design)
  split_banks: false     # assumption: single-ported banks, so the continuous model's
                         # 4 reads per plane take 4 memory cycles

rdp:
  culling: true          # paper: the RDP sends only the rays that meet the volume
  pixel_test_ns: 0       # ns per tested pixel; assumption: the box test of the next pixel
                         # overlaps the current ray's set-up, so a culled pixel costs no time
  ray_setup_ns: 50       # ns to compute and send one ray's (y0, z0, dy, dz, axis);
                         # assumption: half a memory cycle, so the RDP keeps up with the PVM

lut:
  latency_ns: 35         # ns per c/alpha table look-up; assumption: a 35 ns SRAM of the era
  pipeline_stages: 1     # assumption: one look-up at a time (not pipelined)

vcp:
  arity: 2               # paper: a binary tree of VCP nodes
  node_latency_ns: 80    # ns per VCP node operation (K = K1 + a1 K2, a = a1 a2);
                         # assumption: one multiply-add under a memory cycle
  node_pipeline_stages: 1  # internal pipeline stages of a node; assumption: 1 (the paper
                           # pipelines the tree in depth, one level per stage)

sp:
  pixel_ns: 50           # ns to store one pixel value and its Z; assumption: half a cycle

fifo:                    # FIFO depths in rays between units; assumption: 4 each
  rdp_pvm: 4
  pvm_lut: 4
  lut_vcp: 4
  vcp_sp: 4

host:
  link_mb_per_s: 10      # MB/s (10^6 bytes/s) of the host link; assumption: a VME-class bus
  load_volume: false     # false: the volume is resident before the frame (paper's figure)
