"""A scene's volume size (``dse.geometry.view.scene_dims``): ``dse validate`` reads a volume
file's header as ``dse simulate`` does, with the same errors."""

from __future__ import annotations


def test_validate_reads_the_scene_volume_as_simulate_does(tmp_path, run_dse, models_dir):
    import yaml
    cam = {"eye": [60, -40, 30], "look_at": [7.5, 7.5, 7.5]}
    (tmp_path / "missing.yaml").write_text(yaml.safe_dump({"camera": cam,
                                                          "volume": {"path": "gone.vti"}}))
    (tmp_path / "bad.vti").write_bytes(b"<?xml version='1.0'?><VTKFile type=" + b"\0" * 64)
    (tmp_path / "corrupt.yaml").write_text(yaml.safe_dump({"camera": cam,
                                                          "volume": {"path": "bad.vti"}}))
    for name, needle in (("missing.yaml", "volume file not found"),
                         ("corrupt.yaml", "bad.vti")):
        code, out, err = run_dse("validate", tmp_path / name)
        sim = run_dse("simulate", models_dir / "akashi92.yaml", "--scene", tmp_path / name)
        assert code == sim[0] == 2 and needle in err and err == sim[2], (err, sim[2])
