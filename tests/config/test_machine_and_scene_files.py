"""Machine and scene files: typed, frozen, closed to unknown keys, clear errors."""

from __future__ import annotations

import re

import pytest
import yaml

from dse.config import MachineConfig, load_machine, load_scene, parse_overrides
from dse.config.yamlsafe import parse_yaml
from dse.errors import InputError


def test_paper_model_has_the_papers_values(models_dir):
    cfg = load_machine(models_dir / "akashi92.yaml")
    assert cfg.volume.n == 512
    assert (cfg.screen.width, cfg.screen.height) == (512, 512)
    assert cfg.memory.cycle_ns == 100
    assert cfg.memory.copies == 3
    assert cfg.vcp.arity == 2
    assert cfg.rdp.culling is True
    assert cfg.vmu_nodes == 512


def test_builtin_defaults_equal_the_paper_model_file(models_dir):
    from_file = load_machine(models_dir / "akashi92.yaml").model_dump()
    builtin = MachineConfig().model_dump()
    for key in ("name", "description"):
        from_file.pop(key), builtin.pop(key)
    # The paper's file names the chips it is costed on; the built-in machine names none.
    assert from_file["memory"].pop("part") == "hm628128-10"
    assert builtin["memory"].pop("part") is None
    assert from_file == builtin


def test_every_value_in_the_paper_model_is_commented(models_dir):
    for lineno, line in enumerate((models_dir / "akashi92.yaml").read_text().splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#") or stripped.endswith(":"):
            continue
        if stripped.split(":", 1)[0] in ("schema_version", "name", "description"):
            continue
        assert "#" in line or "fifo" in line or re.match(r"\s+\w+: \d+$", line), \
            f"line {lineno} has no comment: {line!r}"


def test_config_is_frozen():
    cfg = MachineConfig()
    with pytest.raises(Exception):
        cfg.memory.cycle_ns = 5


def test_vmu_nodes_defaults_to_n():
    cfg = load_machine(None, parse_overrides(["volume.n=64"]))
    assert cfg.vmu_nodes == 64


@pytest.mark.parametrize("override, key, rule", [
    ("vcp.node_latency=250", "vcp.node_latency", "unknown key"),
    ("memory.cycle_ns=-1", "memory.cycle_ns", "must be > 0"),
    ("memory.cycle_ns=abc", "memory.cycle_ns", "must be a number"),
    ("rdp.culling=1", "rdp.culling", "must be true or false"),
    ("screen.width=0", "screen.width", "must be >= 1"),
    ("screen.width=2.5", "screen.width", "must be an integer"),
    ("vmu.interpolation=cubic", "vmu.interpolation", "must be one of"),
    ("vmu.nodes=1024", "vmu.nodes", "must be <= volume.n"),
    ("memory.cycle_ns=.nan", "memory.cycle_ns", "finite"),
    ("memory.cycle_ns=.inf", "memory.cycle_ns", "finite"),
    ("memory=5", "memory", "must be a mapping"),
])
def test_bad_overrides_name_key_value_and_rule(override, key, rule, models_dir):
    with pytest.raises(InputError) as ei:
        load_machine(models_dir / "akashi92.yaml", parse_overrides([override]))
    msg = str(ei.value)
    assert key in msg and rule in msg
    assert "akashi92.yaml" in msg or "--set" in msg


def test_unknown_key_lists_allowed_keys(tmp_path):
    f = tmp_path / "m.yaml"
    f.write_text("vcp:\n  node_latncy_ns: 5\n")
    with pytest.raises(InputError) as ei:
        load_machine(f)
    msg = str(ei.value)
    assert str(f) in msg and "vcp.node_latncy_ns" in msg
    assert "node_latency_ns" in msg and "node_pipeline_stages" in msg


def test_unknown_top_level_key(tmp_path):
    f = tmp_path / "m.yaml"
    f.write_text("memroy:\n  cycle_ns: 5\n")
    with pytest.raises(InputError, match=r"memroy.*unknown key.*allowed keys here: .*memory"):
        load_machine(f)


@pytest.mark.parametrize("text, rule", [
    ("a: [1, 2", "malformed YAML"),
    ("a: 1\na: 2\n", "duplicate key"),
    ("x: &a [1]\n" + "".join(f"y{i}: *a\n" for i in range(100)), "aliases"),
    ("- 1\n- 2\n", "top level must be a mapping"),
    ("", "top level must be a mapping"),
    ("a: " + "[" * 40 + "]" * 40, "nested deeper"),
])
def test_hostile_yaml_is_refused(tmp_path, text, rule):
    f = tmp_path / "m.yaml"
    f.write_text(text)
    with pytest.raises(InputError, match=rule) as ei:
        load_machine(f)
    assert str(f) in str(ei.value)


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_machine(tmp_path / "nope.yaml")


def test_override_needs_key_value():
    with pytest.raises(InputError, match="KEY=VALUE"):
        parse_overrides(["memory.cycle_ns"])


def test_overrides_parse_yaml_scalars():
    assert parse_overrides(["rdp.culling=false", "memory.cycle_ns=50", "a.b=x"]) == [
        ("rdp.culling", False), ("memory.cycle_ns", 50), ("a.b", "x")]


def test_schema_version_from_the_future_is_refused():
    with pytest.raises(InputError, match="schema_version"):
        load_machine(None, parse_overrides(["schema_version=99"]))


def test_scene_files_load(tmp_path, data_dir, scenes_dir):
    for f in scenes_dir.glob("*.yaml"):
        load_scene(f)
    load_scene(data_dir / "vectors" / "vector1.yaml")


@pytest.mark.parametrize("camera, key, rule", [
    ({"eye": [1, 2, 3], "look_at": [1, 2, 3]}, "camera.eye", "equals camera.look_at"),
    ({"eye": [0, 0, 0], "look_at": [0, 0, 5]}, "camera.up", "parallel to the view direction"),
    ({"eye": [0, 0, 0], "look_at": [5, 0, 0], "up": [0, 0, 0]}, "camera.up", "zero vector"),
    ({"eye": [0, 0, 0], "look_at": [5, 0, 0], "fov_deg": 180}, "camera.fov_deg", "< 180"),
    ({"eye": [0, 0, 0], "look_at": [5, 0, 0], "projection": "parallel"},
     "camera.parallel_scale", "required"),
    ({"eye": [0, 0], "look_at": [5, 0, 0]}, "camera.eye", ""),
])
def test_bad_cameras(tmp_path, camera, key, rule):
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump({"camera": camera, "volume": {"dims": [4, 4, 4]}}))
    with pytest.raises(InputError) as ei:
        load_scene(f)
    assert key in str(ei.value) and rule in str(ei.value) and str(f) in str(ei.value)


def test_parse_yaml_accepts_plain_documents():
    assert parse_yaml("a: 1\nb: [1, 2]\n", "x") == {"a": 1, "b": [1, 2]}
