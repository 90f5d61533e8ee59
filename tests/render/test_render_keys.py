"""The renderer's machine and scene keys: defaults, and the bad values each refuses."""

from __future__ import annotations

import pytest

from dse.config import MachineConfig, load_machine
from dse.config.base import validate
from dse.config.scene import SceneConfig
from dse.errors import InputError
from dse.machine.timing import machine_timing

CAM = {"eye": [40, -30, 20], "look_at": [7, 7, 7]}


def test_new_machine_keys_default_to_the_model_file(models_dir):
    a = load_machine(models_dir / "akashi92.yaml")
    b = MachineConfig()
    for part in ("lut", "vcp", "vmu"):
        assert getattr(a, part) == getattr(b, part)
    assert b.lut.delta_d_levels == "exact" and b.lut.output_bits is None
    assert b.vcp.datapath_bits is None


@pytest.mark.parametrize("over, needle", [
    (("lut.delta_d_levels", 0), 'must be an integer in 1 ... 4096 or "exact"'),
    (("lut.delta_d_levels", "many"), 'must be an integer in 1 ... 4096 or "exact"'),
    (("lut.output_bits", 1), "must be >= 2"),
    (("vcp.datapath_bits", 40), "must be <= 24"),
    (("vmu.interpolation", "cubic"), "must be one of"),
])
def test_bad_renderer_machine_keys(over, needle):
    with pytest.raises(InputError, match=needle):
        load_machine(None, [over])


def test_literal_formula_is_timed_like_the_continuous_model():
    c = machine_timing(load_machine(None, [("vmu.interpolation", "continuous")]))
    lit = machine_timing(load_machine(None, [("vmu.interpolation", "bilinear_literal")]))
    assert lit == c and c.pvm_cycles_per_ray == 4 * 1


@pytest.mark.parametrize("volume, needle", [
    ({"synthetic": "sphere", "size": 8, "params": {"radios": 2}}, "volume.params.radios"),
    ({"synthetic": "blobs", "size": 8, "params": {"sigma_min": 0.5, "sigma_max": 0.1}},
     "volume.params.sigma_min = 0.5: must be <= sigma_max"),
    ({"synthetic": "torus", "size": 8}, "unknown generator; known: blobs, marschner-lobb"),
    ({"synthetic": "sphere", "size": [8, 8, 1]}, "every edge must be in 2 ... 4096"),
    ({"path": "pyvista-examples:../etc/passwd"}, "plain file name"),
])
def test_bad_volume_sources(volume, needle):
    with pytest.raises(InputError, match=needle):
        validate(SceneConfig, {"camera": CAM, "volume": volume}, "s.yaml")


@pytest.mark.parametrize("extra, needle", [
    ({"masks": [{"type": "plane", "point": [0, 0, 0]}]}, "masks[0].normal: is required"),
    ({"masks": [{"type": "box", "lo": [0, 0, 5], "hi": [1, 1, 1]}]}, "masks[0].lo"),
    ({"masks": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 0]}]}, "zero vector"),
    ({"masks": [{"type": "plane", "point": [0, 0, 0], "normal": [1, 0, 0], "lo": [0, 0, 0]}]},
     "does not belong to a plane mask"),
    ({"sp": {"ambient": 1.5}}, "sp.ambient = 1.5: must be <= 1"),
    ({"render": {"early_ray_termination": 0}}, "must be > 0"),
    ({"render": {"reference_step": 2}}, "render.reference_step = 2: must be <= 1"),
])
def test_bad_masks_filters_and_options(small_scene, extra, needle):
    with pytest.raises(InputError) as e:
        small_scene(**extra)
    assert needle in str(e.value)
