"""Hostile and random input to the config loaders: a clean InputError or a valid config, never
a traceback or a hang."""

from __future__ import annotations

import string

import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from dse.cli import main
from dse.config import load_machine, load_scene
from dse.errors import InputError

KEYS = ["volume", "n", "screen", "width", "height", "memory", "cycle_ns", "vmu", "nodes",
        "interpolation", "rdp", "culling", "vcp", "node_latency_ns", "camera", "eye",
        "look_at", "fov_deg", "dims", "schema_version", "x", "&a", "*a", "<<"]

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**30, 10**30), st.floats(allow_nan=True),
    st.text(alphabet=string.printable, max_size=12), st.sampled_from([".nan", ".inf", "-.inf",
                                                                       "1e999", "0x10", "~"]))
trees = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(KEYS), inner, max_size=4)),
    max_leaves=25)


def _load_any(path):
    for loader in (load_machine, load_scene):
        try:
            loader(path)
        except InputError as exc:
            msg = str(exc)
            assert msg and "\n" not in msg.strip() and str(path) in msg


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(tree=trees)
def test_random_documents_give_a_clean_error_or_a_config(tmp_path, tree):
    f = tmp_path / "m.yaml"
    f.write_text(yaml.safe_dump(tree, allow_unicode=True) if not isinstance(tree, str) else tree)
    _load_any(f)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.text(alphabet=string.printable + "{}[]&*!|>'\"%@`", max_size=200))
def test_random_text_gives_a_clean_error_or_a_config(tmp_path, text):
    f = tmp_path / "m.yaml"
    f.write_text(text)
    _load_any(f)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.integers(0, 4000))
def test_truncated_model_files(tmp_path, cut, models_dir):
    text = (models_dir / "akashi92.yaml").read_text()
    f = tmp_path / "m.yaml"
    f.write_text(text[: cut % (len(text) + 1)])
    _load_any(f)


@pytest.mark.parametrize("text", [
    # the billion laughs: nine levels of ten aliases each
    "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n"
        for p, c in zip("abcdefgh", "bcdefghi")),
    "volume: {n: 99999999999999999999999999999999999}\n",
    "memory: {cycle_ns: 1e400}\n",
    "memory: {cycle_ns: !!python/object:os.system [echo hi]}\n",
    "screen: !!binary aGVsbG8=\n",
    "\x00\x01\x02",
    "a: " + "[" * 5000 + "]" * 5000,
    "<<: *nope\n",
    "? [1, 2]\n: x\n",
], ids=["billion-laughs", "huge-int", "huge-float", "python-object", "binary", "nul-bytes",
        "deep-nesting", "undefined-alias", "complex-key"])
def test_hostile_documents_exit_2_via_the_cli(tmp_path, capsys, text):
    f = tmp_path / "m.yaml"
    f.write_bytes(text.encode("utf-8", "surrogatepass"))
    code = main(["simulate", str(f), "--fidelity", "analytic"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and str(f) in err


def test_non_utf8_file(tmp_path, capsys):
    f = tmp_path / "m.yaml"
    f.write_bytes(b"volume: {n: \xff\xfe}\n")
    assert main(["validate", str(f)]) == 2
    assert "not UTF-8" in capsys.readouterr().err
