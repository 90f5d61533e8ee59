"""dse: a design-space explorer for volume-rendering hardware.

The first machine it models is the ray-casting computer of Akashi et al. (Kyoto
University, early 1990s).  From a notebook::

    import dse
    cfg = dse.load_machine("models/akashi92.yaml", [("memory.cycle_ns", 50)])
    result = dse.simulate(cfg, fidelity="auto")      # the standard view
    result.frame_time_s, result.bottleneck, result.to_json()

The names below are the package's surface (``dse.__all__``); each is imported on first
use, so ``import dse`` loads none of the heavy libraries (numba, VTK, Optuna, ...).

* :func:`simulate` -- frame timing of a machine on a scene (:mod:`dse.api`);
* :func:`load_machine`, :func:`load_scene` -- read and validate model and scene files,
  with ``--set``-style overrides; :class:`MachineConfig`, :class:`SceneConfig` -- the
  typed configs they return;
* :class:`TimingResult` -- what every tier returns; :data:`FIDELITIES` -- the tier names;
* :func:`render_image` -- the image the machine would show, beside a reference rendering;
* :func:`run_sweep`, :func:`run_search` -- a sweep or a search file into a results folder;
* :class:`InputError` -- every problem with the user's input (file, key, value, rule).

README.md and docs/ describe the tiers, conventions and design decisions.
"""

from __future__ import annotations

__version__ = "0.1.0"

#: The surface, by the module each name comes from; a name is imported on first access.
_SOURCES = {
    "dse.api": ("simulate",),
    "dse.config.load": ("load_machine", "load_scene"),
    "dse.config.machine": ("MachineConfig",),
    "dse.config.scene": ("SceneConfig",),
    "dse.tiers.result": ("TimingResult",),
    "dse.tiers.dispatch": ("FIDELITIES",),
    "dse.render.compare": ("render_image",),
    "dse.sweep.run": ("run_sweep",),
    "dse.optimize.engine": ("run_search",),
    "dse.errors": ("InputError",),
}
_SURFACE = {name: module for module, names in _SOURCES.items() for name in names}

__all__ = sorted(_SURFACE) + ["__version__"]


def __getattr__(name: str):
    """Import a name of the surface on first access (PEP 562)."""
    try:
        module = _SURFACE[name]
    except KeyError:
        raise AttributeError(f"module 'dse' has no attribute {name!r}") from None
    import importlib
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_SURFACE))
