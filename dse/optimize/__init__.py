"""Multi-objective search over a design space (``dse optimize``), on the sweep store.

    search file -> spec (workloads, space, objectives) -> engine (Optuna ask/tell rounds,
    points evaluated as sweep points, stored in ``points``) -> front.json, history.json

``docs/optimize.md`` is the user's guide.
"""

from .engine import SearchSummary, run_search
from .spec import SearchSpec, load_search, search_from_data

__all__ = ["run_search", "SearchSummary", "load_search", "search_from_data", "SearchSpec"]
