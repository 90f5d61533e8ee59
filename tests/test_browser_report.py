"""The HTML reports in a real browser: headless Chromium, driven over the DevTools protocol.

Each page is opened from its file; the test fails on any console error or
uncaught exception, on an image that did not load (naturalWidth 0), and on
any request that is not a ``file:`` or ``data:`` URL (the page must need no
network).  A screenshot of the whole page is saved beside the test's files.

Chromium is Debian's ``chromium`` package (``.ci/run`` installs it).  Without
it these tests FAIL: they are not skipped.
"""

from __future__ import annotations

import asyncio
import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest

from conftest import ROOT

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--hide-scrollbars",
                  "--disable-dev-shm-usage",
                  "--remote-debugging-port=0", "--window-size=1200,900"]
TIMEOUT_S = 120.0


def chromium_path() -> str:
    path = shutil.which("chromium") or ("/usr/bin/chromium" if os.path.exists(
        "/usr/bin/chromium") else None)
    if path is None:
        pytest.fail("Chromium is not installed, and the browser test of the HTML report "
                    "needs it. Install it with `sudo apt-get install chromium` (Debian, "
                    "Ubuntu: `chromium-browser`), `brew install --cask chromium` (macOS) or "
                    "`sudo dnf install chromium` (Fedora), so that `chromium` is on PATH; "
                    "`.ci/run` installs it on Debian")
    return path


class Browser:
    """A headless Chromium with a fresh profile, and the DevTools port it listens on."""

    def __init__(self) -> None:
        self.profile = tempfile.mkdtemp(prefix="dse-chromium-")
        self.proc = subprocess.Popen(
            [chromium_path(), *CHROMIUM_FLAGS, f"--user-data-dir={self.profile}",
             "about:blank"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = Path(self.profile) / "DevToolsActivePort"
        deadline = time.monotonic() + TIMEOUT_S
        while not (port_file.exists() and port_file.read_text().strip()):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.close()
                pytest.fail("Chromium did not start its DevTools server")
            time.sleep(0.05)
        self.port = int(port_file.read_text().splitlines()[0])

    def page_socket(self) -> str:
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/json/list",
                                    timeout=TIMEOUT_S) as r:
            targets = json.loads(r.read())
        return next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        shutil.rmtree(self.profile, ignore_errors=True)


async def open_page(ws_url: str, page_url: str):
    """Connect to a page target over the DevTools protocol, enable the domains whose
    events the checks read, load ``page_url`` and wait for its load event.

    Returns ``(conn, call, events)``: ``call(method, **params)`` sends one command and
    returns its result; every event received so far is appended to ``events``."""
    from tornado.websocket import websocket_connect
    conn = await websocket_connect(ws_url, max_message_size=256 * 2 ** 20)
    events: list[dict] = []
    counter = [0]

    async def call(method: str, **params) -> dict:
        counter[0] += 1
        my_id = counter[0]
        await conn.write_message(json.dumps({"id": my_id, "method": method,
                                             "params": params}))
        while True:
            raw = await asyncio.wait_for(conn.read_message(), TIMEOUT_S)
            if raw is None:
                raise RuntimeError("the DevTools connection closed")
            msg = json.loads(raw)
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            events.append(msg)

    for domain in ("Runtime", "Log", "Network", "Page"):
        await call(f"{domain}.enable")
    await call("Page.navigate", url=page_url)
    while not any(e.get("method") == "Page.loadEventFired" for e in events):
        raw = await asyncio.wait_for(conn.read_message(), TIMEOUT_S)
        if raw is None:
            raise RuntimeError("the DevTools connection closed")
        events.append(json.loads(raw))
    return conn, call, events


async def close_page(conn) -> None:
    """Close the connection and wait for the close handshake, so no socket outlives
    the event loop."""
    conn.close()
    try:
        while await asyncio.wait_for(conn.read_message(), 10.0) is not None:
            pass
    except asyncio.TimeoutError:
        pass


async def _inspect(ws_url: str, page_url: str) -> dict:
    """Load the page; collect errors, requests, image sizes and a full-page screenshot."""
    conn, call, events = await open_page(ws_url, page_url)
    images = await call("Runtime.evaluate", returnByValue=True, awaitPromise=True, expression=(
        "Promise.all(Array.from(document.images).map(i => i.decode().catch(() => null)))"
        ".then(() => Array.from(document.images).map(i => ({src: i.src.slice(0, 40), "
        "complete: i.complete, w: i.naturalWidth, h: i.naturalHeight})))"))
    metrics = await call("Page.getLayoutMetrics")
    size = metrics.get("cssContentSize") or metrics["contentSize"]
    shot = await call("Page.captureScreenshot", format="png", captureBeyondViewport=True,
                      clip={"x": 0, "y": 0, "width": size["width"],
                            "height": min(size["height"], 16000), "scale": 1})
    await close_page(conn)
    errors = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            errors.append(("console", p))
        elif m == "Runtime.exceptionThrown":
            errors.append(("exception", p))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            errors.append(("log", p["entry"].get("text")))
        elif m == "Network.loadingFailed":
            errors.append(("network", p))
    requests = [e["params"]["request"]["url"] for e in events
                if e.get("method") == "Network.requestWillBeSent"]
    return {"errors": errors, "requests": requests, "images": images["result"]["value"],
            "screenshot": base64.b64decode(shot["data"]), "height": size["height"]}


def open_in_chromium(page: Path, screenshot: Path) -> dict:
    browser = Browser()
    try:
        result = asyncio.run(_inspect(browser.page_socket(), page.resolve().as_uri()))
    finally:
        browser.close()
    screenshot.write_bytes(result["screenshot"])
    return result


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


def test_the_committed_reproduction_report_loads_cleanly(tmp_path):
    page = ROOT / "reports" / "reproduce" / "index.html"
    assert page.is_file(), "run dse reproduce to write reports/reproduce/"
    shot = tmp_path / "reproduce.png"
    result = open_in_chromium(page, shot)
    md = (page.parent / "reproduce.md").read_text()
    _check(result, shot, min_images=md.count("](figures/"))
    print(f"screenshot: {shot}")


def test_a_sweep_report_with_failures_and_intervals_loads_cleanly(tmp_path):
    from dse.report.exploration.build import report_sweep
    from test_report_sweep import make_store
    rows = []
    for k, (c, interp) in enumerate((c, i) for c in (50.0, 100.0, 150.0)
                                    for i in ("discrete", "continuous")):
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
    result = open_in_chromium(tmp_path / "r" / "index.html", shot)
    md = (tmp_path / "r" / "report.md").read_text()
    assert "## Failed points" in md and "### Pipeline timeline" in md
    _check(result, shot, min_images=md.count("](figures/"))
    print(f"screenshot: {shot}")


def test_a_broken_image_would_be_caught(tmp_path):
    page = tmp_path / "bad.html"
    page.write_text('<!DOCTYPE html><html><head><meta charset="utf-8">'
                    '<link rel="icon" href="data:,"></head><body>'
                    '<img alt="x" src="data:image/png;base64,AAAA">'
                    '<script>console.error("boom")</script></body></html>')
    result = open_in_chromium(page, tmp_path / "bad.png")
    assert any(kind == "console" for kind, _ in result["errors"])
    assert [i["w"] for i in result["images"]] == [0]
