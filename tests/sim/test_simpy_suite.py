"""SimPy's own test suite and examples, run against dse.sim.

The SimPy sdist of the version pinned in pyproject's test extras is
downloaded with pip and unpacked to a temporary folder.  Its ``tests/`` run
in a pytest subprocess with the plugin simpy_plugin.py of this folder, which
makes ``import simpy`` give dse.sim through the name-only adapter
dse/sim/simpy_compat.py.  Every test must pass except those listed in
EXCLUDED (each with its reason; docs/event-kernel.md lists the same), and each
of those must really fail -- so the list can neither hide a regression nor go
stale.  SimPy's examples that use the subset then run on both kernels with
identical output (integer versions, dse/bench/simpy_examples.py).

CI time: the download (about 1 s from the local index) plus SimPy's suite
(about 5 s) plus the five examples (well under 1 s).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

simpy = pytest.importorskip("simpy")

from dse.bench import simpy_examples as se  # noqa: E402

_HERE = Path(__file__).resolve().parent  # holds simpy_plugin.py

_OUTSIDE = "outside the subset: "
_TEXT = "checks exact message/repr/traceback text: "
EXCLUDED = {
    # Not provided by dse.sim (docs/event-kernel.md, "Not provided").
    **{f"tests/test_resources.py::{t}": _OUTSIDE + "PriorityResource" for t in (
        "test_resource_with_priority_queue", "test_sorted_queue_maxlen")},
    **{f"tests/test_resources.py::{t}": _OUTSIDE + "PreemptiveResource" for t in (
        "test_preemptive_resource", "test_preemptive_resource_timeout_0",
        "test_mixed_preemption", "test_nested_preemption")},
    **{f"tests/test_resources.py::{t}": _OUTSIDE + "Container" for t in (
        "test_container", "test_container_get_queued",
        "test_initial_container_capacity", "test_container_get_put_bounds",
        "test_immediate_get_request",
        *(f"test_container_init_capacity[{p}]" for p in (
            "None-args0", "None-args1", "None-args2", "ValueError-args3",
            "ValueError-args4", "ValueError-args5", "ValueError-args6")))},
    **{f"tests/test_resources.py::{t}": _OUTSIDE + "PriorityStore" for t in (
        "test_priority_store_item_priority", "test_priority_store_stable_order")},
    **{f"tests/test_resources.py::{t}": _OUTSIDE + "FilterStore" for t in (
        "test_initial_store_capacity[FilterStore]", "test_filter_store",
        "test_filter_store_get_after_mismatch", "test_filter_calls_best_case",
        "test_filter_calls_worst_case")},
    **{f"tests/test_rt.py::{t}": _OUTSIDE + "RealtimeEnvironment" for t in (
        "test_rt[0.1]", "test_rt[0.05]", "test_rt[0.15]", "test_rt_multiple_call",
        "test_rt_slow_sim_default_behavior", "test_rt_slow_sim_no_error",
        "test_rt_illegal_until", "test_rt_sync", "test_run_with_untriggered_event")},
    "tests/test_environment.py::test_run_until_value":
        _OUTSIDE + "run(until='3.141592'), a float time given as a string; "
        "dse.sim's time is an int",
    "tests/test_version.py::test_simpy_version":
        _OUTSIDE + "simpy.__version__, the package's version",
    "tests/test_event.py::test_names":
        _TEXT + "repr of events, e.g. '<Timeout(1, value=2) object at 0x...>'; "
        "dse.sim's is '<Timeout object at 0x...>' (its events do not keep the delay)",
    "tests/test_exceptions.py::test_exception_chaining":
        _TEXT + "the whole traceback, including lines of simpy/core.py and the "
        "chain of copies SimPy makes of a failure",
    "tests/test_exceptions.py::test_process_exception_chaining":
        _TEXT + "that one waiter's frames are not in the traceback another waiter "
        "sees; SimPy throws a copy of the failure into each waiter, dse.sim the "
        "original object (docs/event-kernel.md, small differences)",
}


def _pinned_version(root: Path) -> str:
    extras = tomllib.loads((root / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]["test"]
    pins = [re.fullmatch(r"simpy==([\w.]+)", e.split("#")[0].strip()) for e in extras]
    pins = [m.group(1) for m in pins if m]
    assert len(pins) == 1, f"pyproject test extras must pin simpy==X exactly: {extras}"
    return pins[0]


@pytest.fixture(scope="module")
def sdist(tmp_path_factory, root_dir) -> Path:
    """SimPy's sdist of the pinned version, downloaded and unpacked."""
    version = _pinned_version(root_dir)
    assert simpy.__version__ == version, (
        f"installed simpy {simpy.__version__} is not the pinned {version}")
    return se.fetch_sdist(version, tmp_path_factory.mktemp("simpy-sdist"))


def _outcomes(junit: Path) -> dict:
    out = {}
    for case in ET.parse(junit).getroot().iter("testcase"):
        path = case.get("classname", "").replace(".", "/") + ".py"
        nodeid = f"{path}::{case.get('name')}"
        kinds = {child.tag for child in case}
        out[nodeid] = ("failed" if kinds & {"failure", "error"} else
                       "skipped" if "skipped" in kinds else "passed")
    return out


def test_simpy_test_suite_passes_on_dse_sim(sdist, tmp_path, root_dir):
    junit = tmp_path / "junit.xml"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(root_dir), str(_HERE), os.environ.get("PYTHONPATH", "")]))
    # SimPy's own pytest configuration (its pyproject) applies: rootdir is
    # the unpacked sdist; it deselects its pytest-benchmark tests.
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "simpy_plugin", "-p", "no:cacheprovider",
         "tests", "-q", f"--junitxml={junit}", "-o", "junit_family=xunit2"],
        cwd=sdist, env=env, capture_output=True, text=True, timeout=600)
    assert junit.exists(), proc.stdout[-3000:] + proc.stderr[-3000:]
    outcomes = _outcomes(junit)
    # Make sure the plugin really ran dse.sim, not SimPy.
    assert "NotImplementedError: simpy.Container is not provided by dse.sim" in proc.stdout
    failed = {k for k, v in outcomes.items() if v == "failed"}
    unexpected = sorted(failed - set(EXCLUDED))
    assert not unexpected, (f"SimPy tests failing on dse.sim: {unexpected}\n"
                            + proc.stdout[-6000:])
    stale = sorted(set(EXCLUDED) - failed)
    assert not stale, f"excluded tests that do not fail (or do not exist): {stale}"
    assert not [k for k, v in outcomes.items() if v == "skipped"]
    passed = [k for k, v in outcomes.items() if v == "passed"]
    assert len(passed) >= 100, f"only {len(passed)} SimPy tests ran and passed"


def test_exclusions_are_documented(root_dir):
    doc = (root_dir / "docs" / "event-kernel.md").read_text()
    section = doc.split("## Conformance", 1)[1].split("\n## ", 1)[0]
    for nodeid in EXCLUDED:
        name = nodeid.split("::")[1].split("[")[0]
        assert f"`{name}`" in section, f"{nodeid} is excluded but not listed in the docs"
    for name in se.OUTSIDE_SUBSET:
        assert f"`{name}`" in section


@pytest.mark.parametrize("name", sorted(se.EXAMPLES))
def test_simpy_examples_same_output_on_both_kernels(sdist, name):
    scale = se.EXAMPLES[name]
    source = se.example_source(sdist, name)
    code = se.integer_version(source, scale, filename=f"{name}.py")
    ref = se.run_example(code, "simpy", scale)
    got = se.run_example(code, "dse.sim", scale)
    assert len(ref.splitlines()) >= 5
    assert got == ref
    if scale == 1:  # integer delays already: the rewrite changes nothing
        shipped = (sdist / "docs" / "examples" / "code" / f"{name}.out").read_text()
        assert got == shipped
