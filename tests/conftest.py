"""Fixtures every test folder shares: the repository's paths, small machine configs, and
golden files.

Tests take these as fixtures (``def test_x(models_dir): ...``); nothing imports this
module.  A test module that needs a path at collection time (to parametrize over the
shipped models, say) builds it from its own ``__file__``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

_TESTS = Path(__file__).resolve().parent
_ROOT = _TESTS.parent


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", default=False,
                     help="rewrite golden files under tests/golden/ instead of comparing")


@pytest.fixture
def update_golden(request) -> bool:
    """True when pytest runs with ``--update-golden`` (golden files are rewritten)."""
    return bool(request.config.getoption("--update-golden"))


@pytest.fixture(scope="session")
def root_dir() -> Path:
    """The repository's top folder."""
    return _ROOT


@pytest.fixture(scope="session")
def models_dir() -> Path:
    """The shipped machine models, ``models/``."""
    return _ROOT / "models"


@pytest.fixture(scope="session")
def scenes_dir() -> Path:
    """The shipped scenes, ``models/scenes/``."""
    return _ROOT / "models" / "scenes"


@pytest.fixture(scope="session")
def sweeps_dir() -> Path:
    """The shipped sweeps and searches, ``sweeps/``."""
    return _ROOT / "sweeps"


@pytest.fixture(scope="session")
def golden_dir() -> Path:
    """Golden files of modelled figures, ``tests/golden/``."""
    return _TESTS / "golden"


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """Test data kept in the repository, ``tests/data/`` (a clone needs nothing beside it)."""
    return _TESTS / "data"


def _machine(**over):
    from dse.config import load_machine
    return load_machine(None, [(k.replace("__", "."), v) for k, v in over.items()])


@pytest.fixture(scope="session")
def make_machine():
    """``make_machine(vcp__node_latency_ns=250, ...)``: a MachineConfig from the built-in
    defaults with dotted overrides (``a__b=value`` sets ``a.b``)."""
    return _machine


def _golden_compare(path: Path, actual: dict, update: bool, rel: float = 1e-9) -> None:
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


@pytest.fixture
def golden_compare(golden_dir, update_golden):
    """``golden_compare(name, actual, rel=1e-9)``: ``actual`` (case -> fields) against
    ``tests/golden/NAME``, numbers within ``rel``; with ``--update-golden`` the file is
    rewritten instead.  ``update=False`` compares even under ``--update-golden``."""
    def compare(name: str, actual: dict, update: bool | None = None, rel: float = 1e-9):
        _golden_compare(golden_dir / name, actual, update_golden if update is None else update,
                        rel)
    return compare


# Module-level names still imported by test modules not yet moved into their folders.
ROOT, MODELS, SCENES, GOLDEN, DATA = _ROOT, _ROOT / "models", _ROOT / "models" / "scenes", \
    _TESTS / "golden", _TESTS / "data"
machine = _machine


def golden_compare_file(name: str, actual: dict, update: bool, rel: float = 1e-9) -> None:
    _golden_compare(GOLDEN / name, actual, update, rel)
