"""``dse need --vary``: several knobs at once, answered by a search
(:mod:`dse.optimize.need_search`), checked exhaustively."""

from __future__ import annotations

import json

from dse.api import simulate
from dse.cli import main
from dse.config import load_machine

# memory.part=null: the memory cycle is varied below the paper's chip's (docs/cost.md)
SETS = ["volume.n=16", "screen.width=32", "screen.height=32", "memory.part=null"]
CYCLES = (25.0, 50.0, 100.0, 200.0)
NODES = (2, 4, 8, 16)


def _args(model, *extra):
    """``dse need MODEL --fps FPS --set ...`` and ``extra`` (FPS filled in by the test)."""
    out = ["need", str(model), "--fps", "FPS"]
    for s in SETS:
        out += ["--set", s]
    return out + list(extra)


def test_the_cheapest_designs_named_are_the_exhaustive_cheapest(tmp_path, capsys, models_dir):
    model = models_dir / "akashi92.yaml"
    # Every design of the 16, timed by the public API (exact tier), beside the search.
    times = {}
    for c in CYCLES:
        for k in NODES:
            cfg = load_machine(model, [("volume.n", 16), ("screen.width", 32),
                                       ("screen.height", 32), ("memory.cycle_ns", c),
                                       ("memory.part", None),
                                       ("vmu.nodes", k)])
            times[(c, k)] = simulate(cfg, None, fidelity="auto").frame_time_s
    target = sorted(times.values())[len(times) // 2]     # about half the designs meet it
    fps = 1 / target * (1 - 1e-9)
    # VCP nodes by hand: a tree over k leaves has k - 1 nodes; a folded machine (k < n = 16)
    # has one more, the pass accumulator (docs/machine-model.md, "Folded nodes").
    meeting = sorted((k - 1 + (k < 16), t, c, k) for (c, k), t in times.items()
                     if t <= 1 / fps)
    argv = [a if a != "FPS" else repr(fps) for a in _args(model,
        "--vary", "memory.cycle_ns=" + ",".join(map(str, CYCLES)),
        "--vary", "vmu.nodes=" + ",".join(map(str, NODES)),
        "--cost", "cost.vcp_nodes", "--budget", "16", "--jobs", "1", "--json",
        "--out", str(tmp_path / "need"))]
    assert main(argv) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["evaluated"] == 16 and got["meeting"] == len(meeting)
    cheapest = [(d["cost.vcp_nodes"], d["frame_time_s"], d["parameters"]["memory.cycle_ns"],
                 d["parameters"]["vmu.nodes"]) for d in got["cheapest"]]
    assert cheapest == [(float(c), t, cy, k) for c, t, cy, k in meeting[:5]]
    # The store is kept with --out: a report can be drawn from it, a rerun evaluates nothing.
    assert (tmp_path / "need" / "front.json").is_file()


def test_one_knob_or_knob_with_vary_is_refused(capsys, models_dir):
    model = models_dir / "akashi92.yaml"
    one = [a if a != "FPS" else "30" for a in _args(model, "--vary", "memory.cycle_ns=20:200")]
    assert main(one) == 2
    assert "for one knob use --knob KEY" in capsys.readouterr().err
    both = [a if a != "FPS" else "30" for a in _args(model,
        "--vary", "memory.cycle_ns=20:200", "--vary", "vmu.nodes=4,8",
        "--knob", "memory.cycle_ns")]
    assert main(both) == 2
    assert "give one or the other" in capsys.readouterr().err
    bad = [a if a != "FPS" else "30" for a in _args(model,
        "--vary", "memory.cycle_ns=20:x", "--vary", "vmu.nodes=4,8")]
    assert main(bad) == 2
    assert "--vary: memory.cycle_ns" in capsys.readouterr().err
