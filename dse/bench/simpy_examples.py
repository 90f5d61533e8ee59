"""SimPy's own examples (``docs/examples/code/`` of its sdist), run on SimPy
and on dse.sim.

The examples are not copied into this project: :func:`fetch_sdist` downloads
the SimPy source distribution with pip (``pip download simpy==X
--no-binary :all: --no-deps``) and unpacks it.  :func:`integer_version`
rewrites an example's syntax tree so that it runs on integer time, the same
way for both kernels: the first argument of every ``*.timeout(...)`` call and
the ``until`` of every ``*.run(...)`` call become ``_tick(x) = round(x *
scale)`` (with ``scale`` 1, for examples that draw integers already, the
calls are left as they are).  Printed times are then in units of ``1/scale`` of the example's
unit, on both kernels alike.  Module-level constants can be overridden (the
benchmark makes the examples bigger).  :func:`run_example` executes the code
with ``import simpy`` giving either the real SimPy or dse.sim (through the
name-only adapter ``dse.sim.simpy_compat``) and returns what it printed.
"""

from __future__ import annotations

import ast
import contextlib
import io
import subprocess
import sys
import tarfile
from pathlib import Path
from typing import Any

# The examples that use only dse.sim's subset, with the time scale that
# makes their delays integers (1: they draw integers already).  The other two
# need what dse.sim does not provide: gas_station_refuel uses Container,
# machine_shop uses PreemptiveResource.
EXAMPLES = {
    "bank_renege": 1000,
    "carwash": 1,
    "latency": 1,
    "movie_renege": 1000,
    "process_communication": 1,
}
OUTSIDE_SUBSET = {
    "gas_station_refuel": "uses simpy.Container",
    "machine_shop": "uses simpy.PreemptiveResource",
}

# Bigger versions for the benchmark: module-level constants overridden where
# the example is stationary (its queues stay short however long it runs), and
# the example repeated as it is where it is not (movie_renege sells out: a
# longer run only grows the counter's queue).  (overrides, repetitions):
BENCH = {
    "bank_renege": ({"NEW_CUSTOMERS": 20000}, 1),
    "carwash": ({"SIM_TIME": 100000}, 1),
    "latency": ({"SIM_DURATION": 300000}, 1),
    "movie_renege": ({}, 300),
    "process_communication": ({"SIM_TIME": 100000}, 1),
}


def fetch_sdist(version: str, dest: Path) -> Path:
    """Download SimPy *version*'s sdist into *dest* and unpack it; return the
    unpacked folder.  RuntimeError (with pip's message) if pip fails."""
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "pip", "download", f"simpy=={version}",
           "--no-binary", ":all:", "--no-deps",
           "-d", str(dest)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    archives = sorted(dest.glob(f"simpy-{version}.tar.gz"))
    if proc.returncode != 0 or not archives:
        raise RuntimeError(f"could not download the simpy {version} sdist "
                           f"({' '.join(cmd)}): {proc.stderr.strip()[-500:]}")
    with tarfile.open(archives[0]) as tar:
        tar.extractall(dest, filter="data")
    return dest / f"simpy-{version}"


class _Integerise(ast.NodeTransformer):
    """timeout(x, ...) -> timeout(_tick(x), ...); run(until=x) -> run(until=_tick(x));
    module-level ``NAME = ...`` -> ``NAME = override`` for the given names."""

    def __init__(self, scale: int, overrides: dict) -> None:
        self.scale = scale
        self.overrides = overrides

    @staticmethod
    def _tick(node: ast.expr) -> ast.expr:
        return ast.Call(func=ast.Name("_tick", ast.Load()), args=[node], keywords=[])

    def visit_Call(self, node: ast.Call) -> Any:
        self.generic_visit(node)
        if self.scale == 1:
            return node  # integer delays already: the code stays as it is
        name = node.func.attr if isinstance(node.func, ast.Attribute) else None
        if name == "timeout" and node.args:
            node.args[0] = self._tick(node.args[0])
        elif name == "run":
            if node.args:
                node.args[0] = self._tick(node.args[0])
            for kw in node.keywords:
                if kw.arg == "until":
                    kw.value = self._tick(kw.value)
        return node

    def visit_Module(self, node: ast.Module) -> Any:
        for stmt in node.body:
            if (isinstance(stmt, ast.Assign) and len(stmt.targets) == 1
                    and isinstance(stmt.targets[0], ast.Name)
                    and stmt.targets[0].id in self.overrides):
                stmt.value = ast.Constant(self.overrides[stmt.targets[0].id])
        self.generic_visit(node)
        return node


def integer_version(source: str, scale: int, overrides: dict | None = None,
                    filename: str = "<example>") -> Any:
    """Compile *source* with its delays and run limits scaled to integers
    (``round(x * scale)``) and *overrides* of module-level constants; return
    the code object (for :func:`run_example`)."""
    tree = ast.parse(source, filename)
    tree = _Integerise(scale, dict(overrides or {})).visit(tree)
    ast.fix_missing_locations(tree)
    return compile(tree, filename, "exec")


def _tick_for(scale: int):
    def _tick(x):
        return round(x * scale)  # an int for int and float x alike
    return _tick


def run_example(code: Any, kernel: str, scale: int, printed: list | None = None,
                times: int = 1) -> str:
    """Execute compiled example *code* (*times* times, each with fresh
    globals) with ``import simpy`` giving *kernel* (``"simpy"`` or
    ``"dse.sim"``); return its printed output.  With a list *printed*,
    ``print`` is replaced by appending its arguments there (for the
    benchmark: formatting the same text costs both kernels the same, and
    writing it out would only dilute the comparison); then "" is returned."""
    from dse.sim import simpy_compat

    out = io.StringIO()
    old = simpy_compat.install() if kernel == "dse.sim" else None
    try:
        for _ in range(times):
            glb = {"__name__": "__main__", "_tick": _tick_for(scale)}
            if printed is not None:
                glb["print"] = lambda *args, **kw: printed.append(args)
                exec(code, glb)
            else:
                with contextlib.redirect_stdout(out):
                    exec(code, glb)
    finally:
        if old is not None:
            simpy_compat.uninstall(old)
    return out.getvalue()


def example_source(root: Path, name: str) -> str:
    """Source text of example *name* in an unpacked sdist *root*."""
    return (Path(root) / "docs" / "examples" / "code" / f"{name}.py").read_text()
