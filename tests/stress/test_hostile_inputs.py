"""Bad input everywhere: fuzzed sweep and calibration files, hostile volume files and requests
too large for memory all end in a clean one-line error (exit 2), never a traceback or a hang."""

from __future__ import annotations

import string
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from dse.cli import main
from dse.config.calibration import load_calibration
from dse.errors import InputError
from dse.sweep.spec import load_sweep

#: The repository (the truncated real files are listed at collection time).
_ROOT = Path(__file__).resolve().parents[2]

SWEEP_KEYS = ["schema_version", "name", "model", "scenes", "design", "axes", "derived",
              "constraints", "fidelity", "outputs", "samples", "seed", "executor",
              "memory.cycle_ns", "volume.n", "from", "to", "steps", "scale", "&a", "*a", "<<"]
CALIB_KEYS = ["schema_version", "name", "model", "scene", "fidelity", "parameters",
              "observations", "predict", "convergence", "prior", "mean", "sd", "low", "high",
              "value", "sigma", "quantity", "set", "memory.cycle_ns", "&a", "*a", "<<"]

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**30, 10**30), st.floats(allow_nan=True),
    st.text(alphabet=string.printable, max_size=12),
    st.sampled_from([".nan", ".inf", "-.inf", "1e999", "0x10", "~", "standard", "analytic",
                     "../models/akashi92.yaml", "grid", "lhs", "loguniform"]))


def _trees(keys):
    return st.recursive(scalars, lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(keys), inner, max_size=5)),
        max_leaves=30)


def _clean(loader, path):
    try:
        loader(path)
    except InputError as exc:
        msg = str(exc)
        assert msg and "\n" not in msg.strip(), msg


FUZZ = settings(max_examples=120, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@FUZZ
@given(data=st.data())
@pytest.mark.parametrize("loader, keys", [(load_sweep, SWEEP_KEYS),
                                          (load_calibration, CALIB_KEYS)],
                         ids=["sweep", "calibration"])
def test_random_documents(tmp_path, loader, keys, data):
    tree = data.draw(_trees(keys))
    f = tmp_path / "x.yaml"
    f.write_text(yaml.safe_dump(tree) if not isinstance(tree, str) else tree)
    _clean(loader, f)


@FUZZ
@given(text=st.text(alphabet=string.printable + "{}[]&*!|>'\"%@`", max_size=200))
def test_random_text_sweep_and_calibration(tmp_path, text):
    f = tmp_path / "x.yaml"
    f.write_text(text)
    _clean(load_sweep, f)
    _clean(load_calibration, f)


@pytest.mark.parametrize("src", ["sweeps/n-by-cycle.yaml", "sweeps/explore-lhs.yaml",
                                 "sweeps/calibrate/akashi-prototype.yaml"])
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(frac=st.floats(0, 1))
def test_truncated_real_files(tmp_path, src, frac, models_dir):
    text = (_ROOT / src).read_text()
    folder = tmp_path / (_ROOT / src).parent.relative_to(_ROOT)
    folder.mkdir(parents=True, exist_ok=True)
    (tmp_path / "models").mkdir(exist_ok=True)
    (tmp_path / "models" / "akashi92.yaml").write_text((models_dir / "akashi92.yaml").read_text())
    f = folder / "t.yaml"
    f.write_text(text[:int(len(text) * frac)])
    _clean(load_calibration if "calibrate" in src else load_sweep, f)


LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdefgh", "bcdefghi"))
HOSTILE = [LAUGHS + "axes: *i\n", "[" * 10000, "axes: {memory.cycle_ns: {from: 1, to: 1e999, "
           "steps: 3}}\n", "axes: {memory.cycle_ns: {from: .nan, to: 5, steps: 3}}\n",
           "axes: {memory.cycle_ns: {from: 1, to: 5, steps: 1000000000000}}\n",
           "!!python/object/apply:os.system ['true']\n", "design: lhs\nsamples: -1\n",
           "schema_version: 99999999999999999999999\n", "\x00\x01binary", "axes: [1, 2]\n",
           "model: /dev/zero\naxes: {memory.cycle_ns: [1]}\n"]


@pytest.mark.parametrize("text", HOSTILE)
@pytest.mark.parametrize("command", ["sweep", "calibrate"])
def test_hostile_files_exit_2_via_the_cli(tmp_path, capsys, text, command):
    f = tmp_path / "h.yaml"
    f.write_text(text)
    t0 = time.monotonic()
    assert main([command, str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "Traceback" not in err
    assert not (tmp_path / "out" / "results.sqlite").exists()
    assert time.monotonic() - t0 < 60          # a hang guard, not a speed test


# ---------------------------------------------------------------- hostile volume files

def _bad_files(tmp):
    """The hostile volume files of the stress matrix (one set, shared with ``dse stress``)."""
    from dse.stress.volumes import hostile_volume_files
    return hostile_volume_files(tmp)


def test_hostile_volume_files_exit_2_and_write_nothing(tmp_path, capsys, models_dir):
    names = _bad_files(tmp_path)
    for name in names:
        scene = tmp_path / f"{name}.yaml"
        scene.write_text(f"camera: {{eye: [3, -20, 2], look_at: [3, 2, 2]}}\n"
                         f"volume: {{path: {name}}}\n")
        out = tmp_path / "img.exr"
        rc = main(["render", str(models_dir / "akashi92.yaml"), "--scene", str(scene), "-o",
                   str(out), "--set", "screen.width=8", "--set", "screen.height=8"])
        err = capsys.readouterr().err
        assert rc == 2, (name, err)
        assert err.startswith("error:") and err.count("\n") == 1 and "Traceback" not in err, err
        assert not out.exists()
    # and the good file renders, so the refusals are about the files
    scene = tmp_path / "ok.yaml"
    scene.write_text("camera: {eye: [3, -20, 2], look_at: [3, 2, 2]}\nvolume: {path: ok.vti}\n")
    assert main(["render", str(models_dir / "akashi92.yaml"), "--scene", str(scene), "-o",
                 str(tmp_path / "img.exr"), "--set", "screen.width=8",
                 "--set", "screen.height=8"]) == 0


# ---------------------------------------------------------------- too large for memory

def _refused_before_allocation(argv, capsys, needle):
    import tracemalloc
    tracemalloc.start()
    try:
        rc = main(argv)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err, err
    assert needle in err and ("bytes" in err or "GiB" in err), err
    assert peak < 200 << 20, f"{peak:,} bytes allocated before the refusal"
    return err


def test_huge_screen_refused_for_render_and_simulate(tmp_path, capsys, models_dir):
    scene = tmp_path / "s.yaml"
    scene.write_text("camera: {eye: [8, -30, 8], look_at: [8, 8, 8]}\n"
                     "volume: {synthetic: sphere, size: 16}\n")
    big = ["--set", "screen.width=100000", "--set", "screen.height=100000"]
    err = _refused_before_allocation(
        ["render", str(models_dir / "akashi92.yaml"), "--scene", str(scene), "-o",
         str(tmp_path / "x.exr")] + big, capsys, "100000x100000")
    assert "800,000,000,000 bytes" in err            # 80 B per pixel, docs/stress.md
    for fidelity in ("analytic", "event", "auto"):
        _refused_before_allocation(["simulate", str(models_dir / "akashi92.yaml"), "--fidelity",
                                    fidelity] + big, capsys, "100000x100000")
    assert not (tmp_path / "x.exr").exists()


def test_huge_volumes_refused_or_run_without_voxels(tmp_path, capsys, models_dir):
    # The largest synthetic volume the schema allows (4096^3) is refused with its bytes ...
    scene = tmp_path / "s.yaml"
    scene.write_text("camera: {eye: [2000, -9000, 2000], look_at: [2000, 2000, 2000]}\n"
                     "volume: {synthetic: sphere, size: 4096}\n")
    _refused_before_allocation(["render", str(models_dir / "akashi92.yaml"), "--scene", str(scene),
                                "-o", str(tmp_path / "x.exr"), "--set", "volume.n=4096",
                                "--set", "vmu.nodes=4096", "--set", "screen.width=8",
                                "--set", "screen.height=8"], capsys, "4096x4096x4096")
    # ... while timing a 10^6-edge (10^18-voxel) volume needs no voxels and runs.
    dims = tmp_path / "d.yaml"
    dims.write_text("camera: {eye: [500000, -3000000, 500000], look_at: [500000, 500000, "
                    "500000]}\nvolume: {dims: [1000000, 1000000, 1000000]}\n")
    over = ["--set", "volume.n=1000000", "--set", "vmu.nodes=1000000", "--set",
            "screen.width=16", "--set", "screen.height=16"]
    assert main(["simulate", str(models_dir / "akashi92.yaml"), "--scene", str(dims),
                 "--fidelity", "analytic", "--json"] + over) == 0
    import json
    out = json.loads(capsys.readouterr().out)
    assert all(np.isfinite(v) for v in out.values() if isinstance(v, float))
    # and rendering it says that a dims-only scene has no voxels
    assert main(["render", str(models_dir / "akashi92.yaml"), "--scene", str(dims), "-o",
                 str(tmp_path / "y.exr")] + over) == 2
    assert "Traceback" not in capsys.readouterr().err
