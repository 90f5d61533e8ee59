"""What a design costs, through ``dse simulate``, against the rules worked by hand.

The machine (tests/cost/conftest.py): n = 16, a 16 x 16 screen with culling off (256
rays), 16 nodes, 8-bit voxels, 100 ns memory on a 1024-word x 8-bit SRAM (0.5 W
cycling, 0.01 W standing by, $10).
"""

from __future__ import annotations

import json

import pytest

from dse.api import simulate
from dse.config import load_machine
from dse.cost.rules import logic_devices
from dse.tiers import FIDELITIES

#: The frame: 255 rays after the first at one 100 ns memory cycle each, plus one ray's
#: latency through the empty pipeline: RDP set-up 50 + memory 100 + LUT 35 + 4 VCP levels
#: x 80 + SP 50 = 555 ns (docs/machine-model.md): 26,055 ns.
FRAME_S = 255 * 100e-9 + 555e-9
#: 3 copies x 16 nodes = 48 banks of one 16 x 16 plane (256 voxels); a bank is
#: ceil(8 / 8) = 1 chip wide and ceil(256 / 1024) = 1 chip deep: 48 chips.
CHIPS = 48
#: 256 rays x 16 planes x 1 voxel (discrete).
READS = 256 * 16
#: 4096 reads x 1 chip x 0.5 W x 100 ns = 2.048e-4 J, plus 48 chips x 0.01 W x the frame.
ENERGY_J = 4096 * 1 * 0.5 * 100e-9 + 48 * 0.01 * FRAME_S


def _json(run_dse, *argv):
    code, out, err = run_dse("simulate", *argv, "--json")
    assert code == 0, err
    return json.loads(out)


def test_chips_reads_energy_power_and_price_of_the_small_machine(run_dse, small_machine):
    j = _json(run_dse, small_machine(), "--fidelity", "event")
    assert j["frame_time_s"] == pytest.approx(FRAME_S, rel=1e-12)
    assert j["cost"]["memory_chips"] == CHIPS
    assert j["memory_reads"] == READS
    assert j["energy_j"] == pytest.approx(ENERGY_J, rel=1e-12)      # 2.173064e-4 J
    assert j["power_w"] == pytest.approx(ENERGY_J / FRAME_S, rel=1e-12)   # 8.34 W
    assert j["cost"]["price_usd"] == 48 * 10.0 and j["cost"]["price_year"] == 2000
    assert j["cost"]["logic_devices"] is None          # logic.part: null leaves logic out
    assert "sram100" in j["cost_sources"]["memory_chips"]
    assert "sram100.yaml" in j["cost_sources"]["price_usd"]


@pytest.mark.parametrize("fidelity", [f for f in FIDELITIES if f != "auto"])
def test_every_tier_gives_the_same_reads_and_chips(small_machine, fidelity):
    cfg = load_machine(small_machine())
    j = simulate(cfg, fidelity=fidelity).to_json()
    assert j["memory_reads"] == READS and j["cost"]["memory_chips"] == CHIPS


def test_the_continuous_model_reads_four_voxels_a_plane_split_banks_too(small_machine):
    # 256 rays x 16 planes x 4 voxels = 16,384 reads, with or without split banks.
    for split in ("false", "true"):
        path = small_machine(f"vmu: {{interpolation: continuous, split_banks: {split}}}\n",
                             name=f"c{split}")
        j = simulate(load_machine(path), fidelity="analytic").to_json()
        assert j["memory_reads"] == 256 * 16 * 4
    # Split banks: each 256-voxel plane bank becomes four of 64 voxels (one parity class
    # each), one chip apiece: 48 x 4 = 192 chips.
    assert j["cost"]["memory_chips"] == 192


def test_a_folded_machine_reads_every_plane_and_its_banks_hold_their_planes(small_machine):
    # 4 nodes: each bank holds ceil(16 / 4) = 4 planes = 1024 voxels = one chip; 3 x 4 = 12
    # banks, 12 chips; still 16 planes x 256 rays = 4096 reads.
    j = simulate(load_machine(small_machine("vmu: {nodes: 4}\n")), fidelity="event").to_json()
    assert j["cost"]["memory_chips"] == 12 and j["memory_reads"] == READS


def test_triplicated_takes_three_times_the_chips_of_skewed(small_machine):
    tri = simulate(load_machine(small_machine()), fidelity="analytic").to_json()
    skew = simulate(load_machine(small_machine(
        "memory: {cycle_ns: 100, part: parts/sram100.yaml, organisation: skewed, copies: 1}\n",
        name="skew")), fidelity="vector").to_json()
    # Skewed: 16 modules, (x + y + z) mod 16 puts 16^3 / 16 = 256 voxels in each: 16 chips.
    assert skew["cost"]["memory_chips"] == 16
    assert tri["cost"]["memory_chips"] == 3 * skew["cost"]["memory_chips"]
    # The skewed memory's model counts stored voxels only: on the standard view with
    # culling off, rays that miss the volume read nothing (the triplicated nodes cycle
    # in lockstep for every ray: 4096).
    assert 0 < skew["memory_reads"] < tri["memory_reads"] == READS


#: An eye at the volume's centre (x = 7.5) looking down +x, a parallel view 8 voxels high
#: on the 16 x 16 screen: every ray's samples on planes x = 8 ... 15 (in front of the
#: eye) lie inside the volume, those on x = 0 ... 7 behind it.
INSIDE = """\
schema_version: 1
name: inside
camera: {eye: [7.5, 7.5, 7.5], look_at: [20, 7.5, 7.5], up: [0, 0, 1],
         projection: parallel, parallel_scale: 4}
volume: {synthetic: sphere, size: 16}
"""
SKEWED = "memory: {cycle_ns: 100, part: parts/sram100.yaml, organisation: skewed, copies: 1}\n"
PAGE_DRAM = ("memory: {cycle_ns: 100, part: parts/dram100.yaml, kind: page_dram, "
             "page_hit_ns: 50, row_voxels: 16}\n")


@pytest.fixture
def inside(tmp_path):
    """The scene file of :data:`INSIDE`."""
    path = tmp_path / "inside.yaml"
    path.write_text(INSIDE)
    return path


@pytest.mark.parametrize("memory, interp, reads", [
    (SKEWED, "discrete", 256 * 8),            # 256 rays x 8 planes in front x 1 voxel
    (SKEWED, "continuous", 256 * 8 * 4),      # x 4 voxels, all stored (b, c in 3.5 ... 11.5)
    (PAGE_DRAM, "discrete", 256 * 8),
    (PAGE_DRAM, "continuous", 256 * 8 * 4),
    # The triplicated memory's nodes cycle in lockstep once a ray: all 16 planes.
    ("", "discrete", 256 * 16),
])
def test_reads_are_the_models_own_count_of_stored_voxels_in_front_of_the_eye(
        run_dse, small_machine, inside, memory, interp, reads):
    path = small_machine(memory + f"vmu: {{interpolation: {interp}}}\n", name="m")
    for fidelity in ("event", "vector", "analytic"):
        j = _json(run_dse, path, "--scene", inside, "--fidelity", fidelity)
        assert j["rays_dispatched"] == 256
        assert j["memory_reads"] == reads
        chips = j["cost"]["memory_chips"]
        frame = j["frame_time_s"]
        # energy: those reads x 1 chip a read x 0.5 W x the part's 100 ns, plus standby.
        assert j["energy_j"] == pytest.approx(reads * 0.5 * 100e-9 + chips * 0.01 * frame,
                                              rel=1e-12)
    counted = "voxel reads" in j["cost_sources"]["memory_reads"]
    assert counted == bool(memory)


def test_split_banks_on_a_skewed_memory_still_read_every_voxel(small_machine, inside):
    # Split banks read a sample's two voxels of one module in one access (fewer cycles),
    # but each is a read of its own parity bank: 256 x 8 x 4 reads, as unsplit.
    from dse.config import load_scene
    j = {}
    for split in ("false", "true"):
        path = small_machine(SKEWED + f"vmu: {{interpolation: continuous, split_banks: "
                             f"{split}}}\n", name=f"s{split}")
        j[split] = simulate(load_machine(path), load_scene(inside), fidelity="vector",
                            base_dir=inside.parent).to_json()
    assert j["false"]["memory_reads"] == j["true"]["memory_reads"] == 256 * 8 * 4
    assert j["true"]["frame_time_s"] < j["false"]["frame_time_s"]


def test_chips_grow_as_n_cubed_once_a_bank_outgrows_a_chip(small_machine):
    # A bank is one n x n plane; the chip holds 1024 voxels.  n = 32: 96 banks of 1024
    # voxels, 1 chip each (96); n = 64: 192 banks x ceil(4096 / 1024) = 4 -> 768;
    # n = 128: 384 x 16 = 6,144 = 768 x 2^3.
    chips = {}
    for n in (16, 32, 64, 128):
        path = small_machine(name=f"n{n}")
        path.write_text(path.read_text().replace("volume: {n: 16}", f"volume: {{n: {n}}}"))
        chips[n] = simulate(load_machine(path), fidelity="analytic").to_json()["cost"][
            "memory_chips"]
    assert chips == {16: 48, 32: 96, 64: 768, 128: 6144}
    assert chips[128] == chips[64] * 2 ** 3


def test_the_logic_devices_rule_and_its_energy_and_price(small_machine):
    # 2500 LUTs on 1000-LUT devices is 2.5, 500 flip-flops 0.5, 3 BRAMs 0.3, 25 DSPs 2.5:
    # ceil(2.5) = 3 devices.
    assert logic_devices({"luts": 2500, "ffs": 500, "brams": 3, "dsps": 25},
                         {"luts": 1000, "ffs": 1000, "brams": 10, "dsps": 10}) == 3
    from dse.cost import cost_fields, machine_parts
    cfg = load_machine(small_machine("logic: {part: parts/fpga.yaml}\n", name="fpga"))
    cost, beside = cost_fields(cfg, machine_parts(cfg), rays_dispatched=256,
                               frame_time_s=FRAME_S, dims=(16, 16, 16),
                               resources={"luts": 2500, "ffs": 500, "brams": 3, "dsps": 25})
    assert cost["logic_devices"] == 3
    # 3 devices x 2 W typical over the frame on top of the memory's energy; $480 + 3 x $100;
    # the price's year is the later part's.
    assert beside["energy_j"] == pytest.approx(ENERGY_J + 3 * 2.0 * FRAME_S, rel=1e-12)
    assert cost["price_usd"] == 480.0 + 300.0 and cost["price_year"] == 2010


def test_through_simulate_the_logic_is_the_fitted_twin_on_the_device(small_machine):
    from dse.api import logic_resources
    cfg = load_machine(small_machine("logic: {part: parts/fpga.yaml}\n", name="fpga"))
    j = simulate(cfg, fidelity="analytic").to_json()
    res = logic_resources(cfg)
    if res is None:
        pytest.skip("no committed resource fit")
    want = max(-(-res[r] // have) for r, have in
               (("luts", 1000), ("ffs", 1000), ("brams", 10), ("dsps", 10)))
    assert j["cost"]["logic_devices"] == want
    assert j["cost"]["price_usd"] == 480.0 + 100.0 * want


@pytest.mark.parametrize("memory, words", [
    ("{cycle_ns: 50, part: parts/sram100.yaml}", ["memory.cycle_ns = 50", "sram100",
                                                  "cycle_ns = 100"]),
    ("{cycle_ns: 100, part: parts/dram100.yaml}", ["memory.kind = sram", "dram100",
                                                   "kind dram"]),
    ("{cycle_ns: 100, kind: page_dram, part: parts/sram100.yaml}",
     ["memory.kind = page_dram", "sram100", "kind sram"]),
    ("{cycle_ns: 100, part: parts/fpga.yaml}", ["memory part", "fpga"]),
])
def test_a_part_too_slow_or_of_the_wrong_kind_is_refused_naming_both(
        run_dse, small_machine, memory, words):
    path = small_machine(f"memory: {memory}\n", name="bad")
    code, out, err = run_dse("simulate", path)
    assert code == 2 and "Traceback" not in err
    assert str(path) in err and "memory.part" in err
    for w in words:
        assert w in err, (w, err)


def test_a_slower_machine_on_a_faster_part_is_accepted(run_dse, small_machine):
    j = _json(run_dse, small_machine("memory: {cycle_ns: 100, part: parts/sram50.yaml}\n",
                                     name="fast"))
    assert j["cost"]["memory_chips"] == CHIPS


def test_the_library_times_a_design_its_part_cannot_meet_and_says_why(small_machine):
    # dse simulate refuses it (above); dse.simulate times it and leaves the cost out.
    path = small_machine("memory: {cycle_ns: 50, part: parts/sram100.yaml}\n", name="lib")
    j = simulate(load_machine(path), fidelity="analytic").to_json()
    assert j["frame_time_s"] > 0 and j["memory_reads"] == READS
    assert j["cost"]["memory_chips"] is None and j["energy_j"] is None
    assert "memory.cycle_ns = 50" in j["cost_infeasible"] and "sram100" in j["cost_infeasible"]


def test_dse_validate_refuses_a_machine_whose_part_cannot_meet_it(run_dse, small_machine):
    path = small_machine("memory: {cycle_ns: 50, part: parts/sram100.yaml}\n", name="val")
    code, _, err = run_dse("validate", path)
    assert code == 2 and "memory.cycle_ns = 50" in err and "sram100" in err
    code, out, _ = run_dse("validate", small_machine(name="good"))
    assert code == 0 and "ok (machine)" in out
