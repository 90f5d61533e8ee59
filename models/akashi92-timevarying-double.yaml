# Variant: a time-varying volume, broadcast, into a double-buffered volume memory: the next
# frame's volume is loaded while this frame renders (twice the volume memory). The link is
# then the whole period.
schema_version: 1
name: akashi92-timevarying-double
description: akashi92 reloading every frame, broadcast, double-buffered volume memory

host:
  link_mb_per_s: 10      # MB/s of the host link (assumption of the base)
  reload_per_frame: true # variant: a new volume before every frame
  broadcast: true        # variant: one copy stored by the X, Y and Z banks at once
  overlap: true          # variant: a second volume buffer, loaded while the other renders
run:
  frames: 3              # frames back to back; the frame time is the steady-state period

memory:
  part: hm628128-10          # the chip the banks are built of (models/parts/; docs/cost.md): Hitachi 128K x 8 SRAM, 100 ns, of the paper's time
