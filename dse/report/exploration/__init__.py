"""The report of a design-space exploration: ``dse report DIR`` on a sweep or a search.

A sweep (``dse sweep``) or a search (``dse optimize``) explores the design
space and stores its points; this package turns a stored folder into a
report.  It is named *exploration* because it reports either kind, and so
that it reads apart from :mod:`dse.sweep`, the package that runs sweeps.

* :mod:`.build`: the pipeline, ``load_results -> [trace one point] ->
  sweep_document -> write_report`` (:func:`~.build.report_sweep`);
* :mod:`.replay`: the chosen point re-run with the event model, traced (the
  only computation of a report);
* :mod:`.compose`: the report's sections in order (:func:`~.compose.sweep_document`),
  per workload when the points answer several rendering questions;
* the sections: :mod:`.question` (the sweep, its axes, provenance, workloads),
  :mod:`.frame_time`, :mod:`.limits` (bottlenecks, utilisation, the
  timeline), :mod:`.design` (cost, sensitivity, image quality),
  :mod:`.appendix` (benchmark, calibration, failed points, every point),
  :mod:`.search` (a search's fronts) and :mod:`.front` (the data of the
  interactive front the HTML page draws);
* :mod:`.shared`: the report's inputs besides the results, and how it writes
  a time and names a point."""
