"""``dse reproduce``: the full reproduction report, and Markdown and HTML agreeing."""

from __future__ import annotations

import json
import re

import pytest

import dse.report.reproduce.run as rep
from dse.api import simulate
from dse.config.load import load_machine
from dse.report.document import write_report
from dse.report.reproduce.compose import reproduction_document


@pytest.fixture(scope="module")
def small_reproduction():
    mp = pytest.MonkeyPatch()
    mp.setattr(rep, "SIZES_N", (64, 512))
    mp.setattr(rep, "CYCLES_NS", (25, 100))
    mp.setattr(rep, "FINE_CYCLES_NS", (25, 70, 100, 190))
    try:
        result = rep.compute_reproduction(load_machine(None), study=False)
        result["model_source"] = "the built-in defaults"
        yield result
    finally:
        mp.undo()


def _write(result, folder, bench=None):
    doc = reproduction_document(result, bench=bench or [], bench_files=["b.json"] if bench
                                else [])
    payload = json.dumps(rep.results_payload(result), indent=1, sort_keys=True) + "\n"
    write_report(doc, folder, "reproduce.md", extra={"results.json": payload})
    return folder


def test_the_report_tells_the_headline_and_why(small_reproduction, tmp_path):
    out = _write(small_reproduction, tmp_path / "r")
    md = (out / "reproduce.md").read_text()
    assert "| modelled frame, event model | 26.215255 ms |" in md
    assert "| pixels x memory cycle | 262,144 x 100 ns = 26.214400 ms |" in md
    assert "as if 1/4 M were 250,000 (decimal mega): 250,000 x 100 ns = 25 ms, 4.86 % short" \
        in md
    # By hand: 150,290 rays x 100 ns = 15.029 ms; the fill and drain around the PVM, 855 ns
    # (the 955 ns empty-pipeline latency less the memory cycle counted already); and the 69
    # scanlines above the volume's projection, each a 100 ns span set-up of the RDP before
    # the first ray: 15.029000 + 0.000855 + 0.0069 = 15.036755 ms.
    assert "| culling on | 150,290 | 15.036755 ms | 66.50 | pvm |" in md
    assert "| full 512 x 512 frame | 25 ms | 26.215255 ms |" in md
    assert "| every voxel stored 3 times (X, Y, Z banks) | 3n³ bytes = 402,653,184 at n = 512 |" \
        in md
    assert "9 levels, 511 nodes" in md
    # discrete against continuous: 4 reads per plane on single-ported banks
    assert "| continuous | 4 | 60.123755 ms |" in md and "3.998x" in md
    assert "| continuous, split banks | 1 | 15.036755 ms |" in md
    # the scenes of models/scenes with a known size, culling on against off
    assert "| close-oblique | `models/scenes/close-oblique.yaml` | 256 x 256 x 128 |" in md
    assert "Left out: `models/scenes/frog.yaml` (its size is in a volume file)." in md
    assert "The image study is not reported: not asked for." in md
    # the n x cycle table from the vector tier, cross-checked by the event model
    assert "| 512 | 12.031 ms (vcp) | 15.037 ms (pvm) |" in md
    assert "same frame time to the picosecond at the 4 corners" in md
    for name in ("headline", "timeline", "culling", "interpolation", "sweep-lines",
                 "sweep-map", "sweep-bottleneck", "sweep-cost"):
        assert f"](figures/{name}.png)" in md and (out / "figures" / f"{name}.png").is_file()


def test_results_json_holds_the_numbers_and_no_wall_time(small_reproduction, tmp_path):
    out = _write(small_reproduction, tmp_path / "r")
    text = (out / "results.json").read_text()
    assert '"wall_s"' not in text
    data = json.loads(text)
    assert data["full_screen"]["event"]["rays_dispatched"] == 262144
    assert data["full_screen"]["rel_diff"] < 1e-9
    assert all(c["equal"] for c in data["event_checks"]) and len(data["event_checks"]) == 4
    assert {(p["n"], p["cycle_ns"]) for p in data["fine_grid"]} == \
        {(n, c) for n in (64, 512) for c in (25, 70, 100, 190)}
    # The RDP sets up one span per scanline (rdp.cull_mode: spans), so the closed form is
    # only a bound on the standard view and auto takes the exact vector tier.
    assert all(p["tier"] == "vector" for p in data["fine_grid"])


def test_the_same_results_give_the_same_files(small_reproduction, tmp_path):
    a = _write(small_reproduction, tmp_path / "a")
    b = _write(small_reproduction, tmp_path / "b")
    files = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    for f in files:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f


def test_markdown_and_html_carry_the_same_numbers(small_reproduction, tmp_path,
                                                   numbers_of_markdown, numbers_of_html):
    bench = [{"tier": "vector", "run_s": 0.05, "error": 0.0, "label": "p"},
             {"tier": "sampled", "run_s": 0.12, "error": 3e-4, "label": "p"}]
    out = _write(small_reproduction, tmp_path / "r", bench=bench)
    md = numbers_of_markdown((out / "reproduce.md").read_text())
    page = numbers_of_html((out / "index.html").read_text())
    assert len(md) > 150
    assert md == page


def test_a_mismatch_between_the_two_would_be_seen(numbers_of_markdown, numbers_of_html):
    # the comparison itself: a number changed in one rendering is caught
    assert numbers_of_markdown("a 1.5 b\n") != numbers_of_html("<body><p>a 1.6 b</p></body>")


def test_the_committed_report_is_current_small_and_self_contained(root_dir, make_machine,
                                                                   numbers_of_markdown,
                                                                   numbers_of_html):
    folder = root_dir / "reports" / "reproduce"
    files = [p for p in folder.rglob("*") if p.is_file()]
    assert {"reproduce.md", "index.html", "results.json"} <= {p.name for p in files}
    assert sum(p.stat().st_size for p in files) < 2 * 2 ** 20
    md = (folder / "reproduce.md").read_text()
    data = json.loads((folder / "results.json").read_text())
    full = simulate(make_machine(rdp__culling=False), fidelity="event").to_json()
    assert data["full_screen"]["event"]["frame_time_s"] == full["frame_time_s"]
    assert f"| modelled frame, event model | {full['frame_time_s'] * 1e3:.6f} ms |" in md
    for name in re.findall(r"\]\(figures/([^)]+)\)", md):
        assert (folder / "figures" / name).is_file()
    page = (folder / "index.html").read_text()
    assert "https://" not in page and "<script" not in page
    assert numbers_of_markdown(md) == numbers_of_html(page)


@pytest.mark.slow
def test_dse_reproduce_twice_gives_byte_identical_files(tmp_path, monkeypatch):
    monkeypatch.setattr(rep, "SIZES_N", (64, 128))
    monkeypatch.setattr(rep, "CYCLES_NS", (50, 150))
    monkeypatch.setattr(rep, "FINE_CYCLES_NS", (50, 150))
    for name in ("a", "b"):
        rep.run_reproduce(tmp_path / name, study=False)
    for f in sorted(p for p in (tmp_path / "a").rglob("*") if p.is_file()):
        assert f.read_bytes() == (tmp_path / "b" / f.relative_to(tmp_path / "a")).read_bytes()
