"""``dse validate``: check any config file by its kind, as the command that reads it would.

The kind comes from the file's top-level keys (:func:`dse.config.load.detect_kind`):
machine, scene, sweep, search, calibration, expectations or part.  A machine, scene or
part is checked here; the other kinds are checked by the package that runs them (every
sweep point expanded by :mod:`dse.sweep.spec`, a search's names by
:mod:`dse.optimize.spec`, a calibration's observations by :mod:`dse.calibrate.problem`,
an expectations file by :mod:`dse.expect.spec`).  Those packages build on this one,
so they are imported inside the validators, when a file of their kind is checked:
importing :mod:`dse.config` never loads them (and no import cycle forms).
"""

from __future__ import annotations

from pathlib import Path

from .base import validate
from .load import detect_kind, machine_from_dict, read_yaml_file
from .scene import SceneConfig

__all__ = ["validate_file", "VALIDATORS"]


def _machine(data, source: str, path: Path) -> list[str]:
    """A machine model, the parts it names read and fitted to it (docs/cost.md); its
    warnings (:func:`dse.config.notes.machine_warnings`)."""
    from ..cost.design import machine_parts
    from .load import anchor_parts
    from .notes import machine_warnings
    cfg = machine_from_dict(anchor_parts(data, path.resolve().parent), source)
    machine_parts(cfg, source)
    return machine_warnings(cfg, source)


def _part(data, source: str, path: Path) -> None:
    """A part file (``models/parts/``): its figures, their sources, its name."""
    from .part import load_part
    load_part(str(path), source)


def _scene(data, source: str, path: Path) -> None:
    """The scene as ``simulate`` reads it: its camera, and its volume file's header (a
    missing or corrupt volume file is an error here too)."""
    from ..geometry.camera import camera_from_config
    from ..geometry.view import scene_dims
    scene = validate(SceneConfig, data, source)
    camera_from_config(scene.camera)
    scene_dims(scene, source, path.resolve().parent)


def _sweep(data, source: str, path: Path) -> None:
    """A sweep file and every one of its points (the plan ``dse sweep`` writes)."""
    from ..sweep.spec import check_sweep_data   # expands and validates every point
    check_sweep_data(data, source, path)


def _calibration(data, source: str, path: Path) -> None:
    """A calibration file: its model, scenes and each observation's machine (no sampling,
    and the model is not run)."""
    from ..calibrate.problem import build_problem   # checks every observation's machine
    from .calibration import calibration_from_data
    build_problem(calibration_from_data(data, source, path), evaluate=False)


def _search(data, source: str, path: Path) -> None:
    """A search file: its model, workloads, parameters, objectives and constraints."""
    from ..optimize.spec import search_from_data   # the file, its model, scenes and names
    search_from_data(data, source, path)


def _expectations(data, source: str, path: Path) -> None:
    """An expectations file of ``dse check``: its keys, tolerances and files (no run)."""
    from . import load_machine, load_scene
    from ..expect.run import in_case
    from ..expect.spec import load_expectations
    spec = load_expectations(path)            # JSON read as JSON
    for case in spec.cases:
        with in_case(case, spec.source):
            load_machine(case.model, list(case.overrides))
            if case.scene is not None:
                load_scene(case.scene)


#: kind -> validator(data, source, path), returning the file's warnings (or None).
VALIDATORS = {"machine": _machine, "scene": _scene, "sweep": _sweep,
              "calibration": _calibration, "search": _search,
              "expectations": _expectations, "part": _part}


def validate_file(path: str | Path, warnings: list | None = None) -> str:
    """Validate one file at ``path`` (a missing ``models/...`` or ``sweeps/...`` path is
    read from the shipped copy); returns its kind (a key of :data:`VALIDATORS`).

    Raises :class:`dse.errors.InputError` on the first problem.  Warnings (valid but
    strange input, :mod:`dse.config.notes`) are appended to ``warnings`` when given.
    """
    from ..errors import InputError
    data = read_yaml_file(path)
    kind = detect_kind(data)
    check = VALIDATORS.get(kind)
    if check is None:
        raise InputError(f"looks like a {kind} file, which this version cannot check yet",
                         source=str(path))
    from ..io.shipped import shipped_path
    found = check(data, str(path), shipped_path(path))   # relative paths from the real file
    if warnings is not None and found:
        warnings.extend(found)
    return kind
