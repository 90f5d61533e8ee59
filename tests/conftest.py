"""Shared test harness: paths, the golden-file flag, small configs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
SCENES = MODELS / "scenes"
GOLDEN = Path(__file__).resolve().parent / "golden"
#: Test data kept in the repository (a clone needs nothing beside it).
DATA = Path(__file__).resolve().parent / "data"


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", default=False,
                     help="rewrite golden files under tests/golden/ instead of comparing")


@pytest.fixture
def update_golden(request) -> bool:
    return bool(request.config.getoption("--update-golden"))


def machine(**over):
    """A MachineConfig from the built-in defaults with dotted overrides (a.b=value)."""
    from dse.config import load_machine
    return load_machine(None, [(k.replace("__", "."), v) for k, v in over.items()])


def golden_compare(name: str, actual: dict, update: bool, rel: float = 1e-9) -> None:
    """Compare ``actual`` with tests/golden/NAME (numbers within ``rel``), or rewrite it."""
    path = GOLDEN / name
    if update:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(actual, indent=1, sort_keys=True) + "\n")
        return
    assert path.exists(), f"golden file {path} missing: run pytest --update-golden once"
    expected = json.loads(path.read_text())
    assert set(expected) == set(actual), "golden cases differ from the test's cases"
    for case, exp in expected.items():
        got = actual[case]
        for key, val in exp.items():
            if isinstance(val, float) or isinstance(got.get(key), float):
                assert got[key] == pytest.approx(val, rel=rel), (case, key)
            else:
                assert got[key] == val, (case, key)
