"""The package's surface: what ``import dse`` gives, what it loads, and that the command
prints exactly what the library returns."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import dse
from dse.cli import main
from dse.errors import InputError

#: Libraries that neither ``import dse`` nor ``dse --help`` may load: each costs a
#: noticeable start-up or is an optional extra.
HEAVY = ("numba", "scipy", "pyvista", "vtk", "vtkmodules", "dask", "distributed", "optuna",
         "emcee", "OpenImageIO", "amaranth", "matplotlib")


def _loaded_by(code: str, root) -> set[str]:
    """Top-level modules a fresh interpreter has loaded after running ``code``."""
    probe = code + "\nimport sys, json\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         cwd=root, check=True).stdout.splitlines()[-1]
    return {m.split(".")[0] for m in json.loads(out)}


@pytest.mark.parametrize("code", [
    "import dse",
    "import dse; dse.__all__; dse.InputError; dse.FIDELITIES",
    "from dse.cli import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass",
])
def test_import_and_help_load_no_heavy_library(code, root_dir):
    loaded = _loaded_by(code, root_dir)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_the_help_of_every_command_loads_no_heavy_library(root_dir):
    from dse.commands import COMMANDS
    calls = "\n".join(f"try:\n    main([{name!r}, '--help'])\nexcept SystemExit:\n    pass"
                      for name in COMMANDS)
    loaded = _loaded_by("import contextlib, io\nfrom dse.cli import main\n"
                        "with contextlib.redirect_stdout(io.StringIO()):\n"
                        + "\n".join("    " + line for line in calls.splitlines()), root_dir)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_the_surface_is_small_documented_and_every_name_resolves():
    names = [n for n in dse.__all__ if n != "__version__"]
    assert 8 <= len(names) <= 14
    for name in names:
        obj = getattr(dse, name)
        assert obj is not None
        assert name in dse.__doc__, f"dse.{name} is not described in the package docstring"
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        dse.nothing_here


def test_the_surface_answers_a_timing_question_from_a_fresh_interpreter(root_dir):
    code = ("import dse\n"
            "cfg = dse.load_machine('models/akashi92.yaml', [('screen.width', 32),"
            " ('screen.height', 32)])\n"
            "r = dse.simulate(cfg, fidelity='auto')\n"
            "assert isinstance(r, dse.TimingResult) and isinstance(cfg, dse.MachineConfig)\n"
            "print(r.fidelity, r.bottleneck, r.frame_time_ps)\n"
            "try:\n    dse.load_machine('models/akashi92.yaml', [('memory.cycle_ns', -1)])\n"
            "except dse.InputError as e:\n    print('refused', e.key)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=root_dir, check=True).stdout.split()
    assert out[:2] == ["vector", "pvm"] and int(out[2]) > 0   # span set-ups: not analytic
    assert out[3:] == ["refused", "memory.cycle_ns"]


def _command_json(capsys, argv) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("model,scene,fidelity,over", [
    ("akashi92.yaml", None, "event", ["screen.width=48", "screen.height=48"]),
    ("akashi92.yaml", "close-oblique.yaml", "auto", ["screen.width=40", "screen.height=30"]),
    ("akashi92-dram.yaml", None, "vector", ["screen.width=64", "screen.height=64"]),
    ("akashi92-skewed.yaml", "sphere.yaml", "analytic", ["screen.width=32",
                                                         "screen.height=32"]),
    ("volumepro500.yaml", "parallel-256.yaml", "auto", []),
])
def test_simulate_json_is_the_results_to_json(capsys, models_dir, scenes_dir, model, scene,
                                              fidelity, over):
    from dse.config import load_machine, load_scene, parse_overrides
    argv = ["simulate", str(models_dir / model), "--fidelity", fidelity, "--json"]
    argv += [a for kv in over for a in ("--set", kv)]
    if scene:
        argv += ["--scene", str(scenes_dir / scene)]
    printed = _command_json(capsys, argv)
    cfg = load_machine(models_dir / model, parse_overrides(over))
    result = dse.simulate(cfg, load_scene(scenes_dir / scene) if scene else None,
                          fidelity=fidelity, source=str(scenes_dir / scene) if scene else
                          "(standard view)", base_dir=scenes_dir if scene else None)
    expected = json.loads(json.dumps(result.to_json()))
    printed.pop("wall_s"), expected.pop("wall_s")
    assert printed == expected
    assert "cost" in printed and "memory_bytes" in printed


def test_an_unknown_tier_is_refused_with_the_allowed_ones(make_machine):
    from dse.machine.raystream import full_stream
    from dse.machine.timing import machine_timing
    from dse.tiers import FIDELITIES, run_tier
    cfg = make_machine(screen__width=4, screen__height=4)
    for call in (lambda: dse.simulate(cfg, fidelity="exact"),
                 lambda: run_tier("exact", machine_timing(cfg), full_stream(16))):
        with pytest.raises(InputError) as info:
            call()
        assert info.value.value == "exact"
        assert all(name in info.value.rule for name in FIDELITIES)


def test_an_unknown_tier_on_the_command_line_exits_2(capsys, models_dir):
    with pytest.raises(SystemExit) as info:
        main(["simulate", str(models_dir / "akashi92.yaml"), "--fidelity", "exact"])
    assert info.value.code == 2
    assert "invalid choice: 'exact'" in capsys.readouterr().err
