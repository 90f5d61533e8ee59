"""The HTML reports in a real browser: headless Chromium, driven over the DevTools protocol.

Each page is opened from its file; a test fails on any console error or uncaught
exception, on an image that did not load (naturalWidth 0), and on any request that is
not a ``file:`` or ``data:`` URL (the page must need no network).  A screenshot of the
whole page is saved beside the test's files.  Without Chromium these tests fail.
"""

from __future__ import annotations

from pathlib import Path


def _check(result: dict, screenshot: Path, min_images: int) -> None:
    assert result["errors"] == []
    assert all(u.split(":", 1)[0] in ("file", "data") for u in result["requests"]), \
        result["requests"]
    assert len(result["images"]) >= min_images
    bad = [i for i in result["images"] if not i["complete"] or i["w"] <= 0 or i["h"] <= 0]
    assert bad == []
    data = screenshot.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    width = int.from_bytes(data[16:20], "big")
    height = int.from_bytes(data[20:24], "big")
    assert width >= 1000 and height > 2000 and result["height"] > 2000


def test_the_committed_reproduction_report_loads_cleanly(tmp_path, root_dir, chromium):
    page = root_dir / "reports" / "reproduce" / "index.html"
    assert page.is_file(), "run dse reproduce to write reports/reproduce/"
    shot = tmp_path / "reproduce.png"
    result = chromium.inspect(page, shot)
    md = (page.parent / "reproduce.md").read_text()
    _check(result, shot, min_images=md.count("](figures/"))
    print(f"screenshot: {shot}")


def test_a_sweep_report_with_failures_and_intervals_loads_cleanly(tmp_path, make_store,
                                                                   chromium):
    from dse.report.exploration.build import report_sweep
    rows = []
    for c, interp in ((c, i) for c in (50.0, 100.0, 150.0) for i in ("discrete", "continuous")):
        t = (0.012 + 1e-4 * c) * (4 if interp == "continuous" else 1)
        ok = (c, interp) != (150.0, "continuous")
        rows.append({"config": {"memory.cycle_ns": c, "vmu.interpolation": interp},
                     "status": "done" if ok else "failed", "frame_time_s": t if ok else None,
                     "ci_low_s": t * 0.995 if ok else None, "ci_high_s": t * 1.005 if ok else None,
                     "error": None if ok else "RuntimeError: lost", "tier": "sampled",
                     "bottleneck": "pvm" if ok else None, "utilization_pvm": 0.9 if ok else None,
                     "utilization_vcp": 0.6 if ok else None})
    make_store(tmp_path / "s", rows, ["memory.cycle_ns", "vmu.interpolation"],
               fidelity="sampled")
    report_sweep(tmp_path / "s", tmp_path / "r")
    shot = tmp_path / "sweep.png"
    result = chromium.inspect(tmp_path / "r" / "index.html", shot)
    md = (tmp_path / "r" / "report.md").read_text()
    assert "## Failed points" in md and "### Pipeline timeline" in md
    _check(result, shot, min_images=md.count("](figures/"))
    print(f"screenshot: {shot}")


def test_a_broken_image_would_be_caught(tmp_path, chromium):
    page = tmp_path / "bad.html"
    page.write_text('<!DOCTYPE html><html><head><meta charset="utf-8">'
                    '<link rel="icon" href="data:,"></head><body>'
                    '<img alt="x" src="data:image/png;base64,AAAA">'
                    '<script>console.error("boom")</script></body></html>')
    result = chromium.inspect(page, tmp_path / "bad.png")
    assert any(kind == "console" for kind, _ in result["errors"])
    assert [i["w"] for i in result["images"]] == [0]
