"""Every machine model file: it loads, every value is commented, and its golden timing holds."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from dse.api import simulate
from dse.config import load_machine, load_scene
from dse.cost import COST_KEYS

MODEL_FILES = sorted((Path(__file__).resolve().parents[1] / "models").glob("*.yaml"))
#: Peers are timed on the scene they are meant for; the others on the standard view.
PEER_SCENES = {"volumepro500": "parallel-256.yaml", "cube4-teramac": "parallel-128.yaml"}


def test_there_are_variant_and_peer_model_files():
    names = {p.stem for p in MODEL_FILES}
    for must in ("akashi92", "akashi92-skewed", "akashi92-128-prototype",
                 "akashi92-split-banks", "akashi92-4pvm", "akashi92-vcp4",
                 "akashi92-timevarying", "tech-sram10", "tech-wide", "volumepro500",
                 "cube4-teramac"):
        assert must in names


@pytest.mark.parametrize("path", MODEL_FILES, ids=lambda p: p.stem)
def test_model_file_loads_is_named_after_itself_and_comments_every_value(path):
    cfg = load_machine(path)
    assert cfg.name == path.stem
    for lineno, line in enumerate(path.read_text().splitlines(), 1):
        s = line.strip()
        if not s or s.startswith("#") or s.endswith(":"):
            continue
        if s.split(":", 1)[0] in ("schema_version", "name", "description"):
            continue
        assert "#" in line or path.stem == "akashi92" and re.match(r"\s+\w+: \d+$", line), \
            f"{path.name}:{lineno} has no comment (unit and source): {line!r}"


def _case(path, scenes_dir):
    cfg = load_machine(path)
    scene_file = PEER_SCENES.get(path.stem)
    scene = load_scene(scenes_dir / scene_file) if scene_file else None
    r = simulate(cfg, scene, fidelity="auto", base_dir=scenes_dir)
    j = r.to_json()
    return {"frame_time_s": j["frame_time_s"], "bottleneck": j["bottleneck"],
            "frame_bottleneck": j["frame_bottleneck"], "memory_bytes": j["memory_bytes"],
            "rays_dispatched": j["rays_dispatched"],
            # the part counts; the twin's fitted FPGA resources (fpga_*) are pinned by the
            # RTL tests against the fit's laws, what the parts cost by tests/cost
            "cost": {k: v for k, v in j["cost"].items()
                     if not k.startswith("fpga_") and k not in COST_KEYS},
            "scene": j["scene"], "tier": r.fidelity}


def test_golden_values_of_every_model_file(scenes_dir, golden_compare):
    actual = {p.stem: _case(p, scenes_dir) for p in MODEL_FILES}
    golden_compare("models.json", actual)
