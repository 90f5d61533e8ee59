"""``dse simulate`` on machines that are valid but unlike the paper's: a warning, then the run."""

from __future__ import annotations

import json

import pytest


@pytest.mark.parametrize("n, needle", [
    (100, "volume.n = 100 is not a power of two (the paper's machine has n = 2^k); the VCP "
          "tree over its 100 VMU nodes (arity 2) is padded to 128 leaves, 7 levels"),
    (1, "volume.n = 1: the volume is one voxel"),
])
def test_strange_but_valid_machines_get_a_warning_and_run(capsys, models_dir, n, needle):
    from dse.cli import main
    code = main(["simulate", str(models_dir / "akashi92.yaml"), "--set", f"volume.n={n}",
                 "--set", "screen.width=16", "--set", "screen.height=16", "--fidelity", "auto",
                 "--json"])
    cap = capsys.readouterr()
    out, err = cap.out, cap.err
    assert code == 0 and json.loads(out)["rays_total"] == 256
    assert err.startswith("warning: ") and needle in err
