"""What reports read: a sweep's stored results and the other inputs, as plain data.

* :mod:`.results`: a sweep store's rows, read once, with its axes, constants
  and derived keys told apart (:func:`~.results.load_results`);
* :mod:`.workloads`: which points answer the same rendering question, and the
  strata of the categorical axes within one;
* :mod:`.cells`: points by cell over pairs of axes, and the unit that limits a
  group of points;
* :mod:`.sensitivity`: which axes move frame time most, from the points alone;
* :mod:`.cost`: a point's hardware cost as the model counts it;
* :mod:`.inputs`: the tier benchmark, a calibration's bands and a search's
  front and history;
* :mod:`.timeline`: per-ray, per-unit times of the event model, for the
  pipeline Gantt chart (the one part that runs the model again).

Nothing here draws or writes; the readers in :mod:`.results` and
:mod:`.inputs` are the only functions that open files.
"""
