"""Parameter sweeps: expansion of sweep files, executors (local processes, Dask), the store.

    sweep file -> validated points (spec) -> chunks on an executor (point)
               -> one committed row per point (store) -> CSV / Parquet (export)

``run_sweep(path, out_dir)`` is the whole pipeline; ``docs/sweeps.md`` is the
user's guide.
"""

from .run import SweepSummary, run_sweep
from .spec import SweepSpec, load_sweep, plan_points

__all__ = ["run_sweep", "SweepSummary", "load_sweep", "plan_points", "SweepSpec"]
