"""The paper's reproduction (``dse reproduce``): its constants, steps, peers, report and figures.

* :mod:`.paper`: the paper's published figures (25 ms per frame, 1/4 Mpixel
  read as 250,000 pixels) and the reproduction's grid, the only place they
  are written;
* :mod:`.run`: the computation, one step after another (the tiers each uses
  are in its docstring), and :func:`~.run.run_reproduce`, which writes the
  report folder;
* :mod:`.assumptions`: a step and its sections (what culling costs the RDP,
  what each assumed unit time moves), the example of the two hooks
  (:data:`.run.STEPS`, :data:`.compose.SECTIONS`);
* :mod:`.compose`: the report as a Document, section by section, from the
  computed dict only (nothing here but :mod:`.run` imports :mod:`.run`); the
  sections are in :mod:`.sections` (headline, culling, benchmark, claims),
  :mod:`.interpolation`, :mod:`.grid` (n x memory cycle) and
  :mod:`.against_rtl` (the register-transfer twin's committed results);
* :mod:`.figures` and :mod:`.study`: the figures only this report draws, and
  the image study's;
* :mod:`.peers`: published figures of other machines against the same
  framework (``python -m dse.report.reproduce.peers`` prints the tables)."""
