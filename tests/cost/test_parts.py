"""Part files: validated as strictly as machine files; the shipped catalogue and models."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from dse.config import load_machine
from dse.config.part import load_part
from dse.errors import InputError


ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("old, new, key, rule", [
    ("width_bits: 8", "width_bits: 8\nwidth_pins: 8", "width_pins", "unknown key"),
    ("cycle_ns: 100", 'cycle_ns: "100"', "cycle_ns", "number"),
    ("name: p", "name: q", "name", "file's name"),
    ('  price_usd: "assumption: a round number for a test"\n', "", "sources.price_usd",
     "is required"),
    ("kind: sram", "kind: rom", "kind", "must be one of"),
    ("capacity_bits: 8192", "capacity_bits: 8193", "capacity_bits", "whole number"),
])
def test_a_bad_part_file_names_file_key_value_and_rule(tmp_path, sram_text, old, new, key,
                                                       rule):
    text = textwrap.dedent(sram_text.format(name="p", kind="sram", cycle=100))
    assert old in text
    path = tmp_path / "p.yaml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError) as e:
        load_part(str(path))
    assert e.value.source == str(path) and e.value.key == key
    assert rule in e.value.rule


def test_a_bad_part_named_by_a_machine_is_exit_2(run_dse, tmp_path, small_machine, parts):
    parts["sram100"].write_text(parts["sram100"].read_text().replace("width_bits: 8",
                                                                     "width_bits: eight"))
    code, _, err = run_dse("simulate", small_machine())
    assert code == 2 and "width_bits" in err and "sram100.yaml" in err


def test_every_shipped_part_validates_and_sources_every_figure():
    files = sorted((ROOT / "models" / "parts").glob("*.yaml"))
    kinds = {}
    for f in files:
        p = load_part(f.stem)
        kinds.setdefault(p.kind, []).append(p)
        for key, text in p.sources.items():
            # a data sheet's page, table or title, a publication's series, or an assumption
            low = text.lower()
            assert any(w in low for w in ("p. ", "table", "title", "series", "assumption")), \
                (p.name, key, text)
    era = lambda ps: [p for p in ps if 1989 <= p.year <= 1993]   # noqa: E731
    assert len(era(kinds["sram"])) >= 2 and len(era(kinds["dram"])) >= 2
    assert any(p.year >= 2020 for p in kinds["sram"]) and any(p.year >= 2020
                                                               for p in kinds["dram"])
    assert [p.name for p in kinds["fpga"]] == ["lfe5u-85f"]


def test_every_shipped_model_names_parts_that_fit_it():
    from dse.cost import machine_parts
    for f in sorted((ROOT / "models").glob("*.yaml")):
        cfg = load_machine(f)
        machine_parts(cfg, str(f))              # refuses a part that does not fit
        if cfg.memory.part is not None:
            part = load_part(cfg.memory.part)
            assert cfg.memory.cycle_ns >= part.cycle_ns
            assert part.kind == {"sram": "sram", "page_dram": "dram"}[cfg.memory.kind]
    assert load_machine(ROOT / "models" / "akashi92.yaml").memory.part == "hm628128-10"


def test_the_papers_machine_on_128k_x_8_srams_is_3072_chips():
    from dse.api import simulate
    j = simulate(load_machine(ROOT / "models" / "akashi92.yaml"), fidelity="analytic").to_json()
    # 3 x 512 banks of one 512 x 512 plane (256 KiB); a 131,072-word chip holds half a bank.
    assert j["cost"]["memory_chips"] == 3 * 512 * 2 == 3072


def test_the_banks_of_every_shipped_model_hold_what_memory_bytes_counts():
    # The banks the chips are counted over are those memory_bytes counts: every pipeline,
    # buffer, node and copy (split banks in four, skewed modules by their residues); when
    # the nodes divide n they hold exactly n^3 voxels a copy.
    from dse.cost.rules import bank_shapes
    from dse.machine.hardware import memory_bytes
    for f in sorted((ROOT / "models").glob("*.yaml")):
        cfg = load_machine(f)
        held = sum(count * voxels for count, voxels in bank_shapes(cfg))
        if cfg.volume.n % cfg.vmu_nodes == 0 and not (
                cfg.vmu.split_banks and cfg.memory.organisation == "skewed"):
            assert held * cfg.volume.voxel_bytes == memory_bytes(cfg), f.stem
        else:
            assert held * cfg.volume.voxel_bytes >= memory_bytes(cfg), f.stem
