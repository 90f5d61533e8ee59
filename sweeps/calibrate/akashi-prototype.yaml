# The Akashi machine's unknown unit times from (synthetic) measurements of the planned 128^3
# prototype, then predictions for the full 512^3 machine beside the paper's published figure.
#
# The paper gives the memory cycle (100 ns) and the headline (25 ms per 512 x 512 frame) but
# no time for the RDP, the LUT, a VCP node or the SP. The authors planned a 128^3 prototype;
# these "prototype measurements" stand in for what a logic analyser on it would give: each
# unit's time per ray (unit_time_s, the unit's interval), 2 % uncertainty, and three frame
# times, 1 % uncertainty. They are synthetic: event-tier values of the 128^3 machine at
# memory.cycle_ns = 100, rdp.ray_setup_ns = 48, lut.latency_ns = 33, vcp.node_latency_ns = 76,
# sp.pixel_ns = 41, each multiplied by (1 + r z), z from numpy.random.default_rng(7)
# .standard_normal() in the order listed (r = 0.02 for unit times, 0.01 for frames), rounded.
#
# The prediction for the paper's full-screen frame is ~26.2 ms: the published 25 ms counts a
# quarter megapixel as 250,000 pixels (262,144 x 100 ns = 26.2 ms), so it falls outside the
# band; that is the paper's rounding, not a miscalibration (see docs/calibration.md).
#
#   dse calibrate sweeps/calibrate/akashi-prototype.yaml
schema_version: 1
name: akashi-prototype
description: >-
  Unit times of Akashi et al.'s machine from synthetic measurements of a 128^3 prototype;
  predictions for the 512^3 machine with the paper's 25 ms beside them.
model: ../../models/akashi92.yaml
scene: standard
fidelity: analytic

parameters:
  memory.cycle_ns: {prior: truncnormal, mean: 100, sd: 20, low: 20, high: 300}  # paper: 100 ns
  rdp.ray_setup_ns: {prior: loguniform, low: 5, high: 500}
  lut.latency_ns: {prior: loguniform, low: 5, high: 500}
  vcp.node_latency_ns: {prior: loguniform, low: 5, high: 500}
  sp.pixel_ns: {prior: loguniform, low: 5, high: 500}

observations:
  - {label: "prototype RDP, per ray", unit_time_s: 4.8e-08, unit: rdp, sigma_rel: 0.02,
     set: {volume.n: 128, screen.width: 128, screen.height: 128}}
  - {label: "prototype PVM, per ray", unit_time_s: 1.006e-07, unit: pvm, sigma_rel: 0.02,
     set: {volume.n: 128, screen.width: 128, screen.height: 128}}
  - {label: "prototype LUT, per ray", unit_time_s: 3.282e-08, unit: lut, sigma_rel: 0.02,
     set: {volume.n: 128, screen.width: 128, screen.height: 128}}
  - {label: "prototype VCP, per ray", unit_time_s: 7.465e-08, unit: vcp, sigma_rel: 0.02,
     set: {volume.n: 128, screen.width: 128, screen.height: 128}}
  - {label: "prototype SP, per ray", unit_time_s: 4.063e-08, unit: sp, sigma_rel: 0.02,
     set: {volume.n: 128, screen.width: 128, screen.height: 128}}
  - label: "prototype frame, standard view"
    set: {volume.n: 128, screen.width: 128, screen.height: 128}
    frame_time_s: 0.00091954
    sigma_rel: 0.01
  - label: "prototype frame, every pixel"
    set: {volume.n: 128, screen.width: 128, screen.height: 128, rdp.culling: false}
    frame_time_s: 0.00164
    sigma_rel: 0.01
  - label: "prototype frame, continuous model (4 reads per plane)"
    set: {volume.n: 128, screen.width: 128, screen.height: 128, vmu.interpolation: continuous}
    frame_time_s: 0.0037628
    sigma_rel: 0.01

walkers: 32
steps: 3000
burn: 750
seed: 128

predict:
  quantity: frame_time_s
  points:
    - label: "512^3, 512 x 512, every pixel (the paper's figure)"
      set: {rdp.culling: false}
      published: 0.025
    - label: "512^3, 512 x 512, standard view (culling)"
      set: {}
    - label: "512^3, continuous model, standard view"
      set: {vmu.interpolation: continuous}
    - label: "256^3, 256 x 256, every pixel"
      set: {volume.n: 256, screen.width: 256, screen.height: 256, rdp.culling: false}
