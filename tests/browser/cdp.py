"""Open an HTML file in headless Chromium and report what a reader would see.

A minimal Chrome DevTools Protocol client (JSON over the websocket of ``--remote-debugging-port``,
through tornado, which dask's distributed already installs): navigate, collect console errors
and exceptions, wait for every ``<video>`` to load, read every image's natural size, then take a
full-page screenshot. Debian's ``chromium`` package is the browser (``.ci/run`` installs it).
"""

from __future__ import annotations

import asyncio
import base64
import contextlib
import json
import os
import re
import signal
import subprocess
import tempfile
import threading
import time
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tests.tools import need_tool

PROBE_JS = """
(async () => {
  const videos = [...document.querySelectorAll('video')];
  const deadline = Date.now() + 20000;
  while (videos.some(v => v.readyState < 2 && !v.error) && Date.now() < deadline) {
    await new Promise(r => setTimeout(r, 50));
  }
  const played = [];
  for (const v of videos) {
    try { await v.play(); v.pause(); played.push(true); } catch (e) { played.push(String(e)); }
  }
  return JSON.stringify({
    images: [...document.images].map(i => ({w: i.naturalWidth, h: i.naturalHeight,
                                            complete: i.complete, alt: i.alt})),
    videos: videos.map((v, k) => ({readyState: v.readyState, duration: v.duration,
                                    w: v.videoWidth, h: v.videoHeight,
                                    error: v.error && v.error.code, played: played[k]})),
    tables: document.querySelectorAll('table').length,
    height: document.documentElement.scrollHeight,
  });
})()
"""


def chromium_path() -> str:
    """Chromium's path; without it the test is skipped (a failure under CI, tests/tools.py)."""
    return need_tool(
        "chromium", "chromium-browser", "google-chrome", install="apt-get install -y chromium"
    )


@dataclass
class PageReport:
    images: list[dict[str, Any]]
    videos: list[dict[str, Any]]
    tables: int
    height_px: int
    console_errors: list[str] = field(default_factory=list)


class Cdp:
    def __init__(self, ws: Any) -> None:
        self.ws = ws
        self.next_id = 0
        self.events: list[dict[str, Any]] = []

    async def call(self, method: str, **params: Any) -> dict[str, Any]:
        self.next_id += 1
        my_id = self.next_id
        await self.ws.write_message(json.dumps({"id": my_id, "method": method, "params": params}))
        while True:
            raw = await asyncio.wait_for(self.ws.read_message(), 60)
            if raw is None:
                raise RuntimeError("DevTools connection closed")
            msg = json.loads(raw)
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    async def wait_event(self, method: str, timeout_s: float = 30.0) -> dict[str, Any]:
        for ev in self.events:
            if ev["method"] == method:
                return ev
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            raw = await asyncio.wait_for(self.ws.read_message(), end - time.monotonic())
            if raw is None:
                break
            msg = json.loads(raw)
            if "method" in msg:
                self.events.append(msg)
                if msg["method"] == method:
                    return msg
        raise TimeoutError(method)

    def console_errors(self) -> list[str]:
        out = []
        for ev in self.events:
            p = ev.get("params", {})
            if ev["method"] == "Runtime.exceptionThrown":
                out.append(json.dumps(p.get("exceptionDetails", {}))[:300])
            elif ev["method"] == "Runtime.consoleAPICalled" and p.get("type") in (
                "error",
                "assert",
            ):
                out.append(" ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif ev["method"] == "Log.entryAdded" and p["entry"].get("level") == "error":
                out.append(f"{p['entry'].get('source')}: {p['entry'].get('text')}")
        return out


def _devtools_port(proc: subprocess.Popen, timeout_s: float = 30.0) -> int:
    assert proc.stderr is not None
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        line = proc.stderr.readline().decode("utf-8", "replace")
        if not line and proc.poll() is not None:
            break
        m = re.search(r"DevTools listening on ws://[^:]+:(\d+)/", line)
        if m:
            return int(m.group(1))
    raise RuntimeError("chromium did not start its DevTools endpoint")


async def _inspect(port: int, url: str, screenshot: Path, width_px: int) -> PageReport:
    from tornado.websocket import websocket_connect

    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as resp:
        targets = json.loads(resp.read())
    page = next(t for t in targets if t.get("type") == "page")
    ws = await websocket_connect(page["webSocketDebuggerUrl"], max_message_size=1 << 30)
    cdp = Cdp(ws)
    try:
        for domain in ("Page", "Runtime", "Log"):
            await cdp.call(f"{domain}.enable")
        await cdp.call(
            "Emulation.setDeviceMetricsOverride",
            width=width_px,
            height=900,
            deviceScaleFactor=1,
            mobile=False,
        )
        await cdp.call("Page.navigate", url=url)
        await cdp.wait_event("Page.loadEventFired")
        res = await cdp.call(
            "Runtime.evaluate", expression=PROBE_JS, awaitPromise=True, returnByValue=True
        )
        data = json.loads(res["result"]["value"])
        metrics = await cdp.call("Page.getLayoutMetrics")
        size = metrics.get("cssContentSize") or metrics["contentSize"]
        shot = await cdp.call(
            "Page.captureScreenshot",
            format="png",
            captureBeyondViewport=True,
            clip={
                "x": 0,
                "y": 0,
                "width": float(size["width"]),
                "height": float(size["height"]),
                "scale": 1,
            },
        )
        screenshot.write_bytes(base64.b64decode(shot["data"]))
        await asyncio.sleep(0.2)  # late console messages
        return PageReport(
            images=data["images"],
            videos=data["videos"],
            tables=int(data["tables"]),
            height_px=int(data["height"]),
            console_errors=cdp.console_errors(),
        )
    finally:
        ws.close()


def inspect_page(html: Path, screenshot: Path, width_px: int = 1200) -> PageReport:
    """Load ``html`` in headless Chromium; write a full-page PNG to ``screenshot``."""
    exe = chromium_path()
    # chromium's helper processes (renderer, crash handler) may still write to the profile for a
    # moment after the browser process dies: kill the whole process group, and do not fail the
    # check on a late file left in the temporary profile
    with tempfile.TemporaryDirectory(
        prefix="bullet-search-chromium-", ignore_cleanup_errors=True
    ) as profile:
        proc = subprocess.Popen(
            [
                exe,
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--no-default-browser-check",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--disable-quic",
                "--mute-audio",
                "--autoplay-policy=no-user-gesture-required",
                "--remote-debugging-port=0",
                f"--user-data-dir={profile}",
                "about:blank",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            env={**os.environ, "DBUS_SESSION_BUS_ADDRESS": "disabled:"},
            start_new_session=True,
        )
        try:
            port = _devtools_port(proc)
            # keep reading chromium's log so a full pipe never blocks it
            threading.Thread(target=proc.stderr.read, daemon=True).start()  # type: ignore[union-attr]
            return asyncio.run(_inspect(port, Path(html).resolve().as_uri(), screenshot, width_px))
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
