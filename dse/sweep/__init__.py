"""Parameter sweeps: expansion of sweep files, executors (local processes, Dask), the store.

    sweep file -> validated points (spec) -> chunks on an executor (point)
               -> one committed row per point (store) -> CSV / Parquet (export)

``run_sweep(path, out_dir)`` is the whole pipeline (:mod:`.run`); ``docs/sweeps.md``
is the user's guide.  The pieces: :mod:`.spec` (the file to validated, hashed points,
with :mod:`.design` for the designs, :mod:`.expr` for derived values and constraints,
:mod:`.identity` for the hashes), :mod:`.point` (what a worker evaluates, with
:mod:`.cache` for the geometry shared by points and :mod:`.images` for the renderer's
metrics), :mod:`.executors`, :mod:`.store` (SQLite), :mod:`.metrics` (a result as
columns), :mod:`.export` and :mod:`.progress`.  The search of ``dse optimize``
(:mod:`dse.optimize`) evaluates its points through the same spec, points and store.
"""

from .run import SweepSummary, run_sweep
from .spec import SweepSpec, load_sweep, plan_points

__all__ = ["run_sweep", "SweepSummary", "load_sweep", "plan_points", "SweepSpec"]
