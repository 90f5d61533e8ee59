# Variant: a time-varying volume sent once per frame, stored by the X, Y and Z banks at once
# (one broadcast copy instead of 3): a third of the link time.
schema_version: 1
name: akashi92-timevarying-broadcast
description: akashi92 reloading every frame, one broadcast copy instead of 3

host:
  link_mb_per_s: 10      # MB/s of the host link (assumption of the base)
  reload_per_frame: true # variant: a new volume before every frame
  broadcast: true        # variant: the X, Y and Z banks store the one copy as it passes
  overlap: false         # one volume buffer
run:
  frames: 3              # frames back to back; the frame time is the steady-state period

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
