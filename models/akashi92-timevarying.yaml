# Variant: a time-varying volume (animating simulation output, a goal of the paper): a new
# 512^3 volume is sent over the host link before every frame, its 3 copies one after the
# other, into the one volume buffer (loading and rendering alternate). Three frames are run;
# the frame time is the steady-state period.
schema_version: 1
name: akashi92-timevarying
description: akashi92 reloading a new volume (3 copies over the host link) before every frame

host:
  link_mb_per_s: 10      # MB/s of the host link (assumption of the base: a VME-class bus)
  reload_per_frame: true # variant: a new volume before every frame
  broadcast: false       # the SCU sends memory.copies = 3 copies one after the other
  overlap: false         # one volume buffer: load, then render, then load
run:
  frames: 3              # frames back to back; the frame time is the steady-state period

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
