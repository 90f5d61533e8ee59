# The ray-casting machine of Akashi, Kitasuka, Susukita, Mori, Nakashima and Tomita
# (Kyoto University, early 1990s), as the paper describes it.
# Every value is either from the paper ("paper") or a documented assumption where the
# paper is silent ("assumption"; the reasons are in docs/machine-model.md).
# Units are in the key names. These values are also the built-in defaults, but for
# memory.part (the built-in machine names no part, so it is not costed).
schema_version: 1
name: akashi92-uncosted
description: Akashi et al.'s triplicated-memory ray-casting machine, 512^3, 512x512

volume:
  n: 512                 # voxels per edge of the volume memory (paper: n x n x n, n = 512)
  voxel_bytes: 1         # bytes per voxel (paper: 1-byte voxel values)

screen:
  width: 512             # pixels (paper: 512 x 512 screen)
  height: 512            # pixels (paper)

memory:
  part: null           # no chip: a test model whose memory cycle is swept freely (docs/cost.md)
  cycle_ns: 100          # ns per memory cycle (paper: 100 ns memory access)
  access_ns: null        # ns from address to data; null = cycle_ns (paper: one 100 ns figure)
  organisation: triplicated  # triplicated: node i holds the planes x=i, y=i, z=i (paper);
                             # skewed: one copy, voxel (x,y,z) in module (x+y+z) mod nodes (Cube)
  copies: 3              # copies of the volume: X, Y and Z banks (paper: triplicated, 3 n^3 bytes)
  refresh_interval_ns: 0 # ns between DRAM refresh requests; 0 = no refresh. Paper: silent;
                         # assumption: off, as in the paper's figure (a DRAM of the era would
                         # refresh about every 15600 ns)
  refresh_ns: 0          # ns the banks are busy per refresh; 0 = off. Paper: silent
                         # (a DRAM of the era: about 2 memory cycles)

vmu:
  nodes: null            # VMU nodes; null = volume.n (paper: n nodes, node i holds the
                         # planes x=i, y=i, z=i); fewer nodes serve ceil(n/nodes) planes each
  interpolation: discrete  # discrete | continuous | bilinear_literal (paper: discrete and
                           # continuous; discrete is the base design; bilinear_literal is the
                           # paper's printed formula with its extra -2xy, kept to show its effect)
  split_banks: false     # assumption: single-ported banks, so the continuous model's
                         # 4 reads per plane take 4 memory cycles

pvm:
  count: 1               # ray pipelines (PVM with its own volume copy, LUTs, VCP tree);
                         # paper: one

rdp:
  count: 1               # RDPs: 1 (deals rays to the pipelines in turn) or pvm.count (paper: one)
  dispatch: pixels       # pixels: one ray per screen pixel (paper: image order);
                         # beams: one beam per voxel column, object order (Cube-4, VolumePro)
  culling: true          # paper: the RDP sends only the rays that meet the volume
  cull_mode: spans       # spans: per scanline the first and last pixel that meets the box,
                         # the rest never visited; pixels: every pixel tested. Paper: silent;
                         # assumption: spans (docs/machine-model.md defends the choice)
  pixel_test_ns: 50      # ns per tested pixel (cull_mode: pixels); assumption: one RDP clock
                         # of 20 MHz, the clock the 50 ns ray set-up assumes
  span_setup_ns: 100     # ns per scanline segment's span (cull_mode: spans); assumption: two
                         # RDP clocks (step the silhouette's two edges, round and clip)
  order: scanline        # scanline: rows top to bottom (paper: image order); tiles: tile_px
  tile_px: 16            # square tiles row by row, scanline order inside (tiles only)
  ray_setup_ns: 50       # ns to compute and send one ray's (y0, z0, dy, dz, axis);
                         # assumption: half a memory cycle, so the RDP keeps up with the PVM

lut:
  latency_ns: 35         # ns per c/alpha table look-up; assumption: a 35 ns SRAM of the era
  pipeline_stages: 1     # assumption: one look-up at a time (not pipelined)
  delta_d_levels: exact  # step-length corrected tables: an integer >= 1 (Delta-d in [1, sqrt 3]
                         # quantised to that many levels) or exact. Paper: the LUT switches to a
                         # table for the ray's Delta-d but gives no count; assumption: exact
  output_bits: null      # bits of each LUT output (K and alpha'); null = float64.
                         # Paper: silent; assumption: ideal arithmetic (study: 8 ... 16 bits)

vcp:
  arity: 2               # paper: a binary tree of VCP nodes
  node_latency_ns: 80    # ns per VCP node operation (K = K1 + a1 K2, a = a1 a2);
                         # assumption: one multiply-add under a memory cycle
  node_pipeline_stages: 1  # internal pipeline stages of a node; assumption: 1 (the paper
                           # pipelines the tree in depth, one level per stage)
  datapath_bits: null    # bits of K and alpha inside the VCP nodes; null = float64.
                         # Paper: silent; assumption: ideal arithmetic (study: 8 ... 16 bits)

sp:
  pixel_ns: 50           # ns to store one pixel value and its Z; assumption: half a cycle
  frame_filter_ns: 0     # ns per frame for the SP's screen filter (histogram equalisation,
                         # depth-gradient shading) after the last pixel; paper: the SP filters
                         # but gives no time; assumption: 0 (no filter in the headline figure)
  double_buffer: false   # two screen memories, so the next frame is stored while the last one
                         # is filtered; paper: silent; assumption: one screen memory

fifo:                    # FIFO depths in rays between units; assumption: 4 each
  rdp_pvm: 4
  pvm_lut: 4
  lut_vcp: 4
  vcp_sp: 4

host:
  link_mb_per_s: 10      # MB/s (10^6 bytes/s) of the host link; assumption: a VME-class bus
  load_volume: false     # false: the volume is resident before the frame (paper's figure)
  reload_per_frame: false  # true: a new volume (time-varying data) is loaded before every
                           # frame; paper: animation of simulation output is a goal, but no
                           # load scheme is given; assumption: false (a static volume)
  broadcast: false       # true: the SCU sends one copy and the X, Y and Z banks store it at
                         # once; false: memory.copies copies are sent; paper: silent
  overlap: false         # true: the next frame's volume is loaded while this frame renders
                         # (needs a second volume buffer); paper: silent; assumption: false

run:
  frames: 1              # frames simulated back to back; > 1 reports the steady-state frame
                         # period (end of the last frame minus the end of the one before)

logic:
  part: null             # the FPGA the logic is costed on (models/parts/); null = not costed: the paper's logic is its own boards
