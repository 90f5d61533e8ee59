"""Multi-objective search over a design space (``dse optimize``), on the sweep store.

    search file -> spec (workloads, space, objectives) -> engine (proposer rounds, points
    evaluated as sweep points, stored in ``points``) -> front.json, history.json

``docs/optimize.md`` is the user's guide.  The pieces: :mod:`.spec` (the search
file resolved as a sweep, so a design has the same ``config_hash`` in both),
:mod:`.fields` (the names objectives and constraints may use), :mod:`.engine` (the
rounds), :mod:`.proposers` (what to evaluate next: :mod:`.pareto_local` on a finite
grid, steered by what :mod:`.known` tells of a design before it is timed, or an Optuna
sampler), :mod:`.screen` (``screen:``, the space timed by a cheap tier first),
:mod:`.log` (the trial log that makes a search resumable),
:mod:`.hypervolume` and :mod:`.outputs` (the fronts and their history).

``dse need`` answers the inverse question here too: :mod:`.need_bisect` one knob at
a time by bisection, :mod:`.need_search` several knobs at once by a search.
"""

from .engine import SearchSummary, run_search
from .spec import SearchSpec, load_search, search_from_data

__all__ = ["run_search", "SearchSummary", "load_search", "search_from_data", "SearchSpec"]
