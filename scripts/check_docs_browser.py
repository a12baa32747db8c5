"""Smoke test of the built site (site/) in headless Chromium.

    python3 scripts/check_docs_browser.py [SITE_DIR]

Serves the site on 127.0.0.1, opens the index, a user-guide page, the theory page,
an API page and a gallery page through the DevTools protocol (websocket-client),
and fails unless on each page: every formula is typeset by KaTeX (no raw TeX
left), every image has loaded, and the console shows no error (console.error,
uncaught exceptions, failed loads). Chromium is Debian's ``chromium`` package
(``apt-get install -y chromium``; scripts/test-all installs it when missing).
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from typing import Any, Dict, List

import websocket

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = {
    "index.html": {"math": 1, "images": 1},
    "guide/tol.html": {"math": 0, "images": 0},
    "theory.html": {"math": 20, "images": 0},
    "api.html": {"math": 0, "images": 0},
    "gallery/faces.html": {"math": 0, "images": 1},
}
# Run in the page after load: what the checks need.
PROBE = r"""
(() => {
  const main = document.body;  // the navigation and table of contents too
  const clone = main.cloneNode(true);
  clone.querySelectorAll("pre, code, .katex").forEach(e => e.remove());
  const text = clone.innerText;
  const raw = [];
  for (const pat of ["\\(", "\\)", "\\[", "\\]", "$$", "\\frac", "\\int", "\\alpha", "\\nu"]) {
    if (text.includes(pat)) raw.push(pat);
  }
  const untypeset = [...document.querySelectorAll(".arithmatex")]
      .filter(e => !e.querySelector(".katex")).map(e => e.textContent.slice(0, 60));
  const imgs = [...document.images];
  const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src);
  return JSON.stringify({
    title: document.title,
    katex: document.querySelectorAll(".katex").length,
    raw, untypeset, images: imgs.length, broken,
    katexFont: document.fonts.check("16px KaTeX_Main"),
  });
})()
"""


class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args: Any) -> None:
        pass


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    raise SystemExit("check_docs_browser: no chromium on PATH (apt-get install -y chromium)")


class Page:
    """One DevTools page target: send commands, collect console errors."""

    def __init__(self, ws_url: str) -> None:
        self.ws = websocket.create_connection(ws_url, timeout=30, suppress_origin=True)
        self.next_id = 0
        self.errors: List[str] = []
        self.events: List[Dict[str, Any]] = []

    def call(self, method: str, **params: Any) -> Dict[str, Any]:
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self._event(msg)

    def _event(self, msg: Dict[str, Any]) -> None:
        method = msg.get("method", "")
        p = msg.get("params", {})
        if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            args = " ".join(
                str(a.get("value", a.get("description", ""))) for a in p.get("args", [])
            )
            self.errors.append(f"console.{p['type']}: {args}")
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            self.errors.append(
                f"exception: {d.get('exception', {}).get('description') or d.get('text')}"
            )
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            self.errors.append(f"log: {e.get('text')} {e.get('url', '')}")
        self.events.append(msg)

    def wait_for(self, method: str, timeout: float) -> None:
        end = time.time() + timeout
        while time.time() < end:
            self.ws.settimeout(max(0.1, end - time.time()))
            try:
                msg = json.loads(self.ws.recv())
            except websocket.WebSocketTimeoutException:
                break
            self._event(msg)
            if msg.get("method") == method:
                self.ws.settimeout(30)
                return
        self.ws.settimeout(30)
        raise RuntimeError(f"timed out waiting for {method}")

    def drain(self, seconds: float) -> None:
        end = time.time() + seconds
        while time.time() < end:
            self.ws.settimeout(max(0.05, end - time.time()))
            try:
                self._event(json.loads(self.ws.recv()))
            except websocket.WebSocketTimeoutException:
                break
        self.ws.settimeout(30)


def check(site: pathlib.Path) -> List[str]:
    failures: List[str] = []
    handler = functools.partial(Quiet, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    profile = tempfile.mkdtemp(prefix="wc-chromium-")
    proc = subprocess.Popen(
        [
            chromium(),
            "--headless=new",
            "--no-sandbox",  # runs as root here
            "--disable-gpu",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-background-networking",
            "--remote-debugging-address=127.0.0.1",
            "--remote-debugging-port=0",
            f"--user-data-dir={profile}",
            "about:blank",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        port = None
        assert proc.stderr is not None
        deadline = time.time() + 30
        while time.time() < deadline and port is None:
            line = proc.stderr.readline()
            m = re.search(r"DevTools listening on ws://127\.0\.0\.1:(\d+)/", line)
            if m:
                port = int(m[1])
        if port is None:
            raise SystemExit("check_docs_browser: chromium did not start (no DevTools port)")
        # Keep reading chromium's stderr so it never blocks on a full pipe.
        threading.Thread(target=proc.stderr.read, daemon=True).start()
        for path, expect in PAGES.items():
            req = urllib.request.Request(
                f"http://127.0.0.1:{port}/json/new?about:blank", method="PUT"
            )
            with urllib.request.urlopen(req, timeout=10) as r:
                target = json.load(r)
            page = Page(target["webSocketDebuggerUrl"])
            for domain in ("Runtime", "Log", "Page"):
                page.call(f"{domain}.enable")
            t0 = time.time()
            page.call("Page.navigate", url=base + path)
            page.wait_for("Page.loadEventFired", 30)
            page.drain(0.5)  # the theme's document$ subscribers (KaTeX) run after load
            res = json.loads(
                page.call("Runtime.evaluate", expression=PROBE, returnByValue=True)["result"][
                    "value"
                ]
            )
            page.drain(0.2)
            seconds = time.time() - t0
            bad = []
            if res["raw"]:
                bad.append(f"raw TeX left: {res['raw']}")
            if res["untypeset"]:
                bad.append(f"formulas not typeset: {res['untypeset'][:3]}")
            if res["katex"] < expect["math"]:
                bad.append(f"{res['katex']} typeset formulas, expected at least {expect['math']}")
            if res["katex"] and not res["katexFont"]:
                bad.append("KaTeX fonts not loaded")
            if res["broken"]:
                bad.append(f"images not loaded: {res['broken']}")
            if res["images"] < expect["images"]:
                bad.append(f"{res['images']} images, expected at least {expect['images']}")
            bad += page.errors[:5]
            if len(page.errors) > 5:
                bad.append(f"... and {len(page.errors) - 5} more console errors")
            status = "ok" if not bad else "FAIL"
            print(
                f"{status:4} {path}: {res['katex']} formulas, {res['images']} images, "
                f"{len(page.errors)} console errors ({seconds:.1f} s)"
            )
            failures += [f"{path}: {b}" for b in bad]
            page.ws.close()
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
        server.shutdown()
        shutil.rmtree(profile, ignore_errors=True)
    return failures


def main() -> int:
    site = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "site"
    if not (site / "index.html").is_file():
        print(
            f"check_docs_browser: {site}/index.html missing: run scripts/build-docs",
            file=sys.stderr,
        )
        return 1
    os.environ.setdefault("HOME", tempfile.gettempdir())
    failures = check(site)
    for f in failures:
        print(f"check_docs_browser: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
