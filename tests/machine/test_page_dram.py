"""Page-mode DRAM (memory.kind: page_dram) and the RDP's scan order against hand-worked
per-ray costs (docs/machine-model.md, "Page-mode DRAM").

The scene: a 3 x 3 x 4 volume seen along +z in parallel projection, 3 x 3 pixels, so
pixel (column c, row q) sends a ray through one voxel column.  With up = (0, 1, 0) the
screen's x runs along world -x: row q = 0 holds x = 2, 1, 0 at y = 2 (then y = 1, 0).
With up = (1, 0, 0) the screen's x runs along +y: row q holds y = 0, 1, 2 at one x.
Every ray's principal axis is z, its in-plane axes (b, c) = (x, y), so in node k's Z
bank the sample of plane i sits at address (i // nodes) * 16 + 4 x + y (n = 4).
Row misses 190 ns, page hits 55 ns.  Every unit but the PVM is (nearly) free: RDP and
span set-ups 0, LUT 0, SP 0, VCP nodes 1 ns; the PVM is the bottleneck and the frame is
the sum of the rays' costs plus the VCP's latency (2 ns for 4 leaves, 3 ns for 2 leaves
in 2 passes: 1 level + the accumulator, plus the second pass 1 ns later).
"""

from __future__ import annotations

import pytest

from dse.api import ray_stream, resolve_geometry, simulate
from dse.config import SceneConfig


NS = 1000
FAST = dict(volume__n=4, screen__width=3, screen__height=3, rdp__ray_setup_ns=0,
            rdp__span_setup_ns=0, lut__latency_ns=0, sp__pixel_ns=0, vcp__node_latency_ns=1,
            memory__kind="page_dram", memory__cycle_ns=190, memory__page_hit_ns=55)


def _scene(up):
    return SceneConfig.model_validate({
        "camera": {"eye": [1, 1, -10], "look_at": [1, 1, 0], "up": list(up),
                   "projection": "parallel", "parallel_scale": 1.5},
        "volume": {"dims": [3, 3, 4]}}, strict=False)


CASES = {
    # Rows of 4 voxels (one x line): consecutive rays change x, every read misses:
    # 9 rays x 190 + 2 = 1712 ns.
    "x-along-scanline": ({"memory__row_voxels": 4}, (0, 1, 0), [190] * 9, 1712),
    # A row holds the whole plane: only the first read misses: 190 + 8 x 55 + 2 = 632 ns.
    "plane-per-row": ({"memory__row_voxels": 16}, (0, 1, 0), [190] + [55] * 8, 632),
    # Screen x along y: a screen row stays in one DRAM row: miss, hit, hit per screen row:
    # 3 x (190 + 55 + 55) + 2 = 902 ns.
    "y-along-scanline": ({"memory__row_voxels": 4}, (1, 0, 0), [190, 55, 55] * 3, 902),
    # 2 nodes for 4 planes: node 0 reads planes 0 and 2 (addresses 16 apart), node 1 planes
    # 1 and 3.  Rows of 16: the two reads of a node are in different rows, both miss:
    # 2 x 190 = 380 per ray, 9 x 380 + 3 = 3423 ns.
    "folded-rows-of-16": ({"memory__row_voxels": 16, "vmu__nodes": 2}, (0, 1, 0),
                          [380] * 9, 3423),
    # Rows of 32 hold both of a node's planes: the first ray misses then hits (245), the
    # others hit twice (110): 245 + 8 x 110 + 3 = 1128 ns.
    "folded-rows-of-32": ({"memory__row_voxels": 32, "vmu__nodes": 2}, (0, 1, 0),
                          [245] + [110] * 8, 1128),
}


@pytest.mark.parametrize("name", list(CASES))
def test_per_ray_costs_and_frame_worked_by_hand(name, make_machine):
    over, up, costs, frame_ns = CASES[name]
    cfg = make_machine(**FAST, **over)
    scene = _scene(up)
    stream = ray_stream(cfg, resolve_geometry(cfg, scene))
    assert stream.dispatched == 9
    assert (stream.pvm_ps // NS).tolist() == costs
    for fidelity in ("event", "vector", "auto"):
        r = simulate(cfg, scene, fidelity=fidelity)
        assert r.frame_time_ps == frame_ns * NS, fidelity
        assert r.bottleneck == "pvm"
    an = simulate(cfg, scene, fidelity="analytic")
    assert an.frame_time_ps <= frame_ns * NS
    samp = simulate(cfg, scene, fidelity="sampled")
    assert samp.frame_time_ps == frame_ns * NS        # too short to sample: every ray


def test_tiles_change_the_order_and_so_the_cost(make_machine):
    # Tiles of 2 x 2: the RDP visits (q, c) = (0,0) (0,1) (1,0) (1,1), then (0,2) (1,2),
    # then (2,0) (2,1), then (2,2).  Screen x along y, rows of 4 (one x line per screen
    # row): each ray's row differs from the last one's whenever q changes:
    # (0,0) miss, (0,1) hit, (1,0) miss, (1,1) hit, (0,2) miss, (1,2) miss,
    # (2,0) miss, (2,1) hit, (2,2) hit: 5 misses, 4 hits = 950 + 220 + 2 = 1172 ns
    # (in scanline order the same view costs 902 ns, above).
    cfg = make_machine(**FAST, memory__row_voxels=4, rdp__order="tiles", rdp__tile_px=2)
    scene = _scene((1, 0, 0))
    stream = ray_stream(cfg, resolve_geometry(cfg, scene))
    assert stream.positions.tolist() == list(range(9))
    assert (stream.pvm_ps // NS).tolist() == [190, 55, 190, 55, 190, 190, 190, 55, 55]
    for fidelity in ("event", "vector"):
        assert simulate(cfg, scene, fidelity=fidelity).frame_time_ps == 1172 * NS


def test_sram_is_unchanged_and_the_config_guards_page_dram(make_machine):
    from dse.errors import InputError
    cfg = make_machine(**{**FAST, "memory__kind": "sram"})
    assert ray_stream(cfg, resolve_geometry(cfg, _scene((0, 1, 0)))).pvm_ps is None
    with pytest.raises(InputError, match="page_hit_ns"):
        make_machine(memory__kind="page_dram", memory__page_hit_ns=300, memory__cycle_ns=190)
    with pytest.raises(InputError, match="triplicated"):
        make_machine(memory__kind="page_dram", memory__organisation="skewed", memory__copies=1)
