"""Fixtures of the register-transfer twin's tests: the twin of a shipped scene, and
``dse rtl`` run in this process."""

from __future__ import annotations

import functools

import pytest

#: The twin's fixed point, its clock (50 ns: the paper's 100 ns memory is 2 clocks, its
#: 50 ns RDP and SP times 1; the LUT and a VCP node 1 clock), and the per-pixel RDP
#: unless a test asks for spans.
FIXED = [("rdp.setup_bits", 16), ("lut.output_bits", 8), ("vcp.datapath_bits", 8),
         ("lut.delta_d_levels", 4), ("rdp.cull_mode", "pixels"), ("rtl.clock_ns", 50),
         ("lut.latency_ns", 50), ("vcp.node_latency_ns", 50)]


@pytest.fixture(scope="session")
def twin(models_dir, scenes_dir):
    """``twin(scene_name, over)``: (cfg, scene, scene path, emulator, RtlParams) of the twin
    of models/akashi92.yaml with the twin's fixed point and ``over`` (a list of (key,
    value)) rendering models/scenes/SCENE_NAME.yaml."""
    from dse.config import load_machine, load_scene
    from dse.io.volume import read_scene_volume
    from dse.rtl.run import _view

    def build(scene_name: str, over: list):
        path = scenes_dir / f"{scene_name}.yaml"
        scene = load_scene(path)
        vol = read_scene_volume(scene, str(path), path.parent)
        cfg = load_machine(models_dir / "akashi92.yaml", FIXED + over)
        p, emu, _cam = _view(cfg, scene, vol, str(path))
        return cfg, scene, path, emu, p
    return build


@pytest.fixture
def dse_rtl(run_dse, models_dir):
    """``dse_rtl(*args)``: ``dse rtl models/akashi92-ecp5.yaml ARGS`` by ``run_dse``;
    returns (exit status, stdout, stderr)."""
    return functools.partial(run_dse, "rtl", models_dir / "akashi92-ecp5.yaml")


@pytest.fixture
def model_clocks():
    """``model_clocks(cfg, scene, path, frame)``: the event model's clocks of the same config
    and scene (:func:`dse.rtl.model.model_frame`: nothing read back from ``frame``), after
    checking its unit counters and FIFO maxima equal to the twin's ``frame``'s."""
    from dse.rtl.model import compare_counters, model_frame

    def check(cfg, scene, path, frame):
        mf = model_frame(cfg, scene, str(path), path.parent)
        assert compare_counters(frame.units, mf.units) == []
        assert compare_counters(frame.fifos, mf.fifos) == []
        return mf.cycles
    return check
