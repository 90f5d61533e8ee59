# A published machine's unknown per-unit time from some of its published figures, and
# predictions of the others beside them: the pipeline-scaling series of Ogata, Pfister et
# al. (2000), 30 frames/s for 256^3 / 512^3 / 1024^3 volumes with 4 / 32 / 256 pipelines
# (as cited in docs/variants.md, source [ogata]; "seen").
#
# How the current model expresses it (no new keys needed): a VolumePro-style pipeline takes
# one sample per clock, so p pipelines sample a ray of n voxels in n/p clocks. In this
# model a PVM with vmu.nodes = p VMU nodes serves ceil(n/p) planes per node, so a ray costs
# ceil(n/p) memory cycles: vmu.nodes plays the pipeline count and memory.cycle_ns the
# pipeline clock period, the unknown. One ray per pixel with no culling (the VolumePro casts
# parallel rays through every pixel of an n x n image), so the camera does not matter.
# The other units are set (top-level `set`) to 8 ns per ray, about one clock: the VolumePro
# pipelines every stage, and with 256 pipelines a 1024-voxel ray takes only 4 clocks, so the
# Akashi defaults (50-80 ns per ray) would become the bottleneck.
# Calibrated on the 256^3 and 512^3 figures; 1024^3 / 256 pipelines is predicted. The
# "~30 frames/s" figures are targets, so sigma_rel: 0.05.
#
#   dse calibrate sweeps/calibrate/peers-pipeline-scaling.yaml
schema_version: 1
name: peers-pipeline-scaling
description: >-
  Pipeline clock of the Ogata/Pfister VolumePro-class series from its 256^3 and 512^3 figures
  (30 frames/s with 4 and 32 pipelines); the 1024^3 / 256-pipeline figure predicted.
model: ../../models/akashi92.yaml
scene: standard
fidelity: analytic
# The LUT and the VCP pay per pass of a folded VMU (docs/machine-model.md, "Folded nodes"):
# in these machines they take a sample per pipeline clock, as the memory does, so they are
# set well below the fitted clock (1 ns a pass) and the memory stays the limit.
set: {rdp.culling: false, rdp.ray_setup_ns: 8, lut.latency_ns: 1, vcp.node_latency_ns: 1,
      sp.pixel_ns: 8}

parameters:
  memory.cycle_ns: {prior: loguniform, low: 1, high: 100}   # pipeline clock period

observations:
  - label: "256^3, 4 pipelines: 30 frames/s"
    set: {volume.n: 256, vmu.nodes: 4, screen.width: 256, screen.height: 256}
    frames_per_s: 30
    sigma_rel: 0.05
  - label: "512^3, 32 pipelines: 30 frames/s"
    set: {volume.n: 512, vmu.nodes: 32, screen.width: 512, screen.height: 512}
    frames_per_s: 30
    sigma_rel: 0.05

walkers: 16
steps: 2000
burn: 500
seed: 2000

predict:
  quantity: frames_per_s
  points:
    - label: "1024^3, 256 pipelines (published 30/s)"
      set: {volume.n: 1024, vmu.nodes: 256, screen.width: 1024, screen.height: 1024}
      published: 30
    - label: "256^3, 4 pipelines (published 30/s, fitted)"
      set: {volume.n: 256, vmu.nodes: 4, screen.width: 256, screen.height: 256}
      published: 30
    - label: "512^3, 32 pipelines (published 30/s, fitted)"
      set: {volume.n: 512, vmu.nodes: 32, screen.width: 512, screen.height: 512}
      published: 30
    - label: "512^3, 4 pipelines (not published)"
      set: {volume.n: 512, vmu.nodes: 4, screen.width: 512, screen.height: 512}
