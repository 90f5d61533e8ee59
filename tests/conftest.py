"""Fixtures every test folder shares: the repository's paths, small machine configs, and
golden files.

Tests take these as fixtures (``def test_x(models_dir): ...``); nothing imports this
module.  A test module that needs a path at collection time (to parametrize over the
shipped models, say) builds it from its own ``__file__``.  Each folder's own
``conftest.py`` adds the fixtures its tests share.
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


@pytest.fixture
def run_dse(capsys):
    """``run_dse(*argv)``: ``dse ARGV`` in this process (paths may be Path objects);
    returns (exit status, stdout, stderr)."""
    from dse.cli import main

    def run(*argv):
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err
    return run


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


# -- Small sweep and search files: the tests of sweeps, searches, reports and the CLI ------------

_MODEL = _ROOT / "models" / "akashi92.yaml"


def _timing_model() -> Path:
    """models/akashi92.yaml without its memory part (not costed, docs/cost.md), for the
    sweeps of the tests whose memory cycle runs below the paper's chip's: written once to
    a temporary folder."""
    import atexit
    import re
    import shutil
    import tempfile
    text = _MODEL.read_text()
    text, n = re.subn(r"(?m)^  part: hm628128-10 .*$", "  part: null", text)
    assert n == 1, "models/akashi92.yaml names its memory part once"
    folder = Path(tempfile.mkdtemp(prefix="dse-tests-"))
    atexit.register(shutil.rmtree, folder, True)
    path = folder / "akashi92.yaml"
    path.write_text(text)
    return path


#: The paper's machine without a memory part: the default model of ``write_sweep``.
_TIMING_MODEL = _timing_model()
_CLOSE = _ROOT / "models" / "scenes" / "close-oblique.yaml"

#: A small analytic sweep over the paper's axes on two scenes (60 points).
_SMALL_SWEEP = f"""
name: small
scenes: [standard, {_CLOSE}]
axes:
  volume.n: {{from: 64, to: 512, steps: 4, scale: log}}
  memory.cycle_ns: {{from: 25, to: 190, steps: 5}}
  rdp.culling: [true, false]
derived:
  vmu.nodes: volume.n
constraints:
  - max(scene.nx, scene.ny, scene.nz) <= volume.n
fidelity: analytic
"""
#: The small sweep on 48 x 40 screens (the same 60 points, each a few times faster).
_TINY_SWEEP = _SMALL_SWEEP.replace("  vmu.nodes: volume.n\n",
                                 "  vmu.nodes: volume.n\n  screen.width: 48\n  screen.height: 40\n")
#: A small search: 24 designs on the standard view of a 32^3 volume, budget 12 (the docs'
#: quick example, tests/data/search-small.yaml, with its model's path made absolute).
_SMALL_SEARCH = (_TESTS / "data" / "search-small.yaml").read_text().replace(
    "model: ../../models/akashi92.yaml", f"model: {_MODEL}")


def _write_sweep(folder: Path, body: str, name: str = "s.yaml",
                 model: Path | None = _TIMING_MODEL) -> Path:
    import textwrap
    text = textwrap.dedent(body)
    if model is not None and "model:" not in text:
        text = f"model: {model}\n" + text
    path = folder / name
    path.write_text(text)
    return path


def _write_search(folder: Path, text: str, name: str = "s.yaml") -> Path:
    import textwrap
    path = folder / name
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture(scope="session")
def write_sweep():
    """``write_sweep(folder, body, name="s.yaml", model=models/akashi92.yaml without its
    memory part)``: write a
    sweep file (``body`` dedented; ``model:`` filled in unless the body sets it or
    ``model`` is None) and return its path."""
    return _write_sweep


@pytest.fixture(scope="session")
def write_search():
    """``write_search(folder, text, name="s.yaml")``: write a search file (``text``
    dedented) and return its path."""
    return _write_search


@pytest.fixture(scope="session")
def small_sweep() -> str:
    """the small sweep, a 60-point analytic sweep on the standard view and
    ``close-oblique.yaml``."""
    return _SMALL_SWEEP


@pytest.fixture(scope="session")
def tiny_sweep() -> str:
    """the tiny sweep, the small sweep's 60 points on 48 x 40 screens."""
    return _TINY_SWEEP


@pytest.fixture(scope="session")
def small_search() -> str:
    """the small search, a 24-design analytic search with budget 12."""
    return _SMALL_SEARCH


@pytest.fixture(scope="session")
def close_scene() -> Path:
    """``models/scenes/close-oblique.yaml``, the second scene of the small sweep."""
    return _CLOSE
