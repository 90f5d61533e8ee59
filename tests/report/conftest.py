"""Fixtures of the report tests: sweep stores and sweep files made for a test, the numbers
of a Markdown file and of an HTML page, and a headless Chromium for the browser tests."""

from __future__ import annotations

import html
import json
import re
from pathlib import Path

import pytest

NUMBER = re.compile(r"[-+−]?\d[\d,]*(?:\.\d+)?(?:e[-+]?\d+)?")


def _make_store(folder, rows: list[dict], value_columns: list[str], **meta) -> Path:
    from dse.config.machine import MachineConfig
    from dse.sweep.identity import canonical_json, sha256_hex
    from dse.sweep.store import Store
    store = Store.open(folder)
    store.set_meta({"identity": "test", "name": meta.get("name", "synthetic"),
                    "sweep_file": "(none)", "value_columns": json.dumps(value_columns),
                    "fidelity": meta.get("fidelity", "analytic"), "outputs": "timing",
                    "planned_points": len(rows), "tool_version": "test"})
    for i, spec in enumerate(rows):
        spec = dict(spec)
        over = spec.pop("config", {})
        data = MachineConfig().model_dump(mode="json")
        for key, value in over.items():
            sec, name = key.split(".")
            data[sec][name] = value
        cfg = canonical_json(data)
        row = {"point_index": i, "config_hash": sha256_hex(cfg + str(i)), "status": "done",
               "frame_time_s": None, "scene": "standard", "scene_index": 0,
               "fidelity": meta.get("fidelity", "analytic"), "outputs": "timing", "seed": i,
               "error": None, "wall_s": 0.001, "tool_version": "test", "config_json": cfg}
        row.update({k: over[k] for k in value_columns if k in over})
        row.update(spec)
        store.add_point(row)
    store.close()
    return Path(folder)


@pytest.fixture(scope="session")
def make_store():
    """``make_store(folder, rows, value_columns, **meta)``: a sweep store written through the
    store's own API.  Each row is ``{"config": {dotted key: value}, column: value, ...}``;
    the config overrides the built-in machine, the other keys are the row's columns."""
    return _make_store


def _numbers_of_markdown(md: str) -> list[str]:
    text = "\n".join(line for line in md.splitlines() if not line.startswith("!["))
    text = re.sub(r"\]\(#[^)]*\)", "]", text)        # contents links
    return NUMBER.findall(text.replace("\\|", "|"))


def _numbers_of_html(page: str) -> list[str]:
    body = page.split("<body>", 1)[1]
    # Scripts are not visible text: the interactive front's data and code.
    body = re.sub(r"<script[^>]*>.*?</script>", " ", body, flags=re.S)
    body = re.sub(r"<[^>]*>", " ", body)             # tags, with their attributes and data
    return NUMBER.findall(html.unescape(body))


@pytest.fixture(scope="session")
def numbers_of_markdown():
    """``numbers_of_markdown(text)``: every number of a Markdown text in order (figure
    links and contents links left out)."""
    return _numbers_of_markdown


@pytest.fixture(scope="session")
def numbers_of_html():
    """``numbers_of_html(page)``: every number of an HTML page's visible text in order (no
    tags, styles, scripts or data)."""
    return _numbers_of_html


# ---------------------------------------------------------------------------------------
# Headless Chromium over the DevTools protocol (the browser tests).  Chromium is Debian's
# ``chromium`` package (``.ci/run`` installs it); without it the browser tests FAIL, they
# are not skipped.

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--hide-scrollbars",
                  "--disable-dev-shm-usage",
                  "--remote-debugging-port=0", "--window-size=1200,900"]
TIMEOUT_S = 120.0


def _chromium_path() -> str:
    import os
    import shutil
    path = shutil.which("chromium") or ("/usr/bin/chromium" if os.path.exists(
        "/usr/bin/chromium") else None)
    if path is None:
        pytest.fail("Chromium is not installed, and the browser test of the HTML report "
                    "needs it. Install it with `sudo apt-get install chromium` (Debian, "
                    "Ubuntu: `chromium-browser`), `brew install --cask chromium` (macOS) or "
                    "`sudo dnf install chromium` (Fedora), so that `chromium` is on PATH; "
                    "`.ci/run` installs it on Debian")
    return path


class _Browser:
    """A headless Chromium with a fresh profile, and the DevTools port it listens on."""

    def __init__(self) -> None:
        import subprocess
        import tempfile
        import time
        self.profile = tempfile.mkdtemp(prefix="dse-chromium-")
        self.proc = subprocess.Popen(
            [_chromium_path(), *CHROMIUM_FLAGS, f"--user-data-dir={self.profile}",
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
        import urllib.request
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/json/list",
                                    timeout=TIMEOUT_S) as r:
            targets = json.loads(r.read())
        return next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")

    def close(self) -> None:
        import shutil
        import subprocess
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        shutil.rmtree(self.profile, ignore_errors=True)


async def _open_page(ws_url: str, page_url: str):
    """Connect to a page target, enable the domains whose events the checks read, load
    ``page_url`` and wait for its load event.  Returns ``(conn, call, events)``:
    ``call(method, **params)`` sends one command and returns its result; every event
    received so far is appended to ``events``."""
    import asyncio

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


async def _close_page(conn) -> None:
    """Close the connection and wait for the close handshake, so no socket outlives the
    event loop."""
    import asyncio
    conn.close()
    try:
        while await asyncio.wait_for(conn.read_message(), 10.0) is not None:
            pass
    except asyncio.TimeoutError:
        pass


def _errors(events: list[dict]) -> list[tuple]:
    """Console errors, uncaught exceptions, error log entries and failed loads."""
    out = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append(("console", p))
        elif m == "Runtime.exceptionThrown":
            out.append(("exception", p))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            out.append(("log", p["entry"].get("text")))
        elif m == "Network.loadingFailed":
            out.append(("network", p))
    return out


def _requests(events: list[dict]) -> list[str]:
    return [e["params"]["request"]["url"] for e in events
            if e.get("method") == "Network.requestWillBeSent"]


async def _inspect(ws_url: str, page_url: str) -> dict:
    import base64
    conn, call, events = await _open_page(ws_url, page_url)
    images = await call("Runtime.evaluate", returnByValue=True, awaitPromise=True, expression=(
        "Promise.all(Array.from(document.images).map(i => i.decode().catch(() => null)))"
        ".then(() => Array.from(document.images).map(i => ({src: i.src.slice(0, 40), "
        "complete: i.complete, w: i.naturalWidth, h: i.naturalHeight})))"))
    metrics = await call("Page.getLayoutMetrics")
    size = metrics.get("cssContentSize") or metrics["contentSize"]
    shot = await call("Page.captureScreenshot", format="png", captureBeyondViewport=True,
                      clip={"x": 0, "y": 0, "width": size["width"],
                            "height": min(size["height"], 16000), "scale": 1})
    await _close_page(conn)
    return {"errors": _errors(events), "requests": _requests(events),
            "images": images["result"]["value"],
            "screenshot": base64.b64decode(shot["data"]), "height": size["height"]}


async def _evaluate(ws_url: str, page_url: str, script: str) -> dict:
    conn, call, events = await _open_page(ws_url, page_url)
    res = await call("Runtime.evaluate", expression=script, returnByValue=True)
    if "exceptionDetails" in res:
        raise AssertionError(res["exceptionDetails"])
    await _close_page(conn)
    return {"value": res["result"]["value"], "errors": _errors(events),
            "requests": _requests(events)}


class Chromium:
    """What the browser tests do with a page: each call starts a fresh headless Chromium
    and closes it again."""

    @staticmethod
    def _run(coro_of):
        import asyncio
        browser = _Browser()
        try:
            return asyncio.run(coro_of(browser.page_socket()))
        finally:
            browser.close()

    def inspect(self, page: Path, screenshot: Path) -> dict:
        """Load ``page``: ``{"errors", "requests", "images", "height"}``, and a full-page
        screenshot written to ``screenshot``."""
        result = self._run(lambda ws: _inspect(ws, Path(page).resolve().as_uri()))
        Path(screenshot).write_bytes(result.pop("screenshot"))
        return result

    def evaluate(self, page: Path, script: str) -> dict:
        """Load ``page`` and run ``script`` (an expression): ``{"value", "errors",
        "requests"}``."""
        return self._run(lambda ws: _evaluate(ws, Path(page).resolve().as_uri(), script))


@pytest.fixture(scope="session")
def chromium() -> Chromium:
    """A headless Chromium driven over the DevTools protocol (see :class:`Chromium`)."""
    return Chromium()
