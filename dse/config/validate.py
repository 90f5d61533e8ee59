"""``dse validate``: check any config file by its kind (machine, scene, sweep, calibration)."""

from __future__ import annotations

from pathlib import Path

from .base import validate
from .load import detect_kind, machine_from_dict, read_yaml_file
from .scene import SceneConfig

__all__ = ["validate_file", "VALIDATORS"]


def _machine(data, source: str, path: Path) -> list[str]:
    from .notes import machine_warnings
    return machine_warnings(machine_from_dict(data, source), source)


def _scene(data, source: str, path: Path) -> None:
    """The scene as ``simulate`` reads it: its camera, and its volume file's header (a
    missing or corrupt volume file is an error here too)."""
    from ..geometry.camera import camera_from_config
    from ..geometry.view import scene_dims
    scene = validate(SceneConfig, data, source)
    camera_from_config(scene.camera)
    scene_dims(scene, source, path.resolve().parent)


def _sweep(data, source: str, path: Path) -> None:
    from ..sweep.spec import check_sweep_data   # expands and validates every point
    check_sweep_data(data, source, path)


def _calibration(data, source: str, path: Path) -> None:
    from ..calibrate.problem import build_problem   # checks every observation's machine
    from .calibration import calibration_from_data
    build_problem(calibration_from_data(data, source, path), evaluate=False)


def _search(data, source: str, path: Path) -> None:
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


#: kind -> validator(data, source, path); later issues register sweeps and calibrations.
VALIDATORS = {"machine": _machine, "scene": _scene, "sweep": _sweep,
              "calibration": _calibration, "search": _search,
              "expectations": _expectations}


def validate_file(path: str | Path, warnings: list | None = None) -> str:
    """Validate one file; returns its kind, raises InputError on the first problem.
    Warnings (valid but strange input, :mod:`dse.config.notes`) are appended to ``warnings``."""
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
