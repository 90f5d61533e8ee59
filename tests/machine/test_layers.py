"""dse.machine's modules import only the layers below them (no cycles)."""

from __future__ import annotations

import ast
from pathlib import Path

import dse.machine

PKG = Path(dse.machine.__file__).parent


def _local_imports(name: str) -> set[str]:
    tree = ast.parse((PKG / f"{name}.py").read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            out.add((node.module or "").split(".")[0])
    return out


def test_tree_hardware_and_timing_are_layered():
    assert _local_imports("tree") == set()
    assert _local_imports("hardware") == {"tree"}
    assert "hardware" in _local_imports("timing") and "tree" in _local_imports("timing")


def test_no_module_of_the_package_imports_one_that_imports_it():
    names = [p.stem for p in PKG.glob("*.py") if p.stem != "__init__"]
    deps = {n: _local_imports(n) & set(names) for n in names}
    for a, used in deps.items():
        for b in used:
            assert a not in deps[b], f"{a} and {b} import each other"
