"""Open the built pages in headless Chromium, offline, and check what a reader sees.

Not a Sphinx extension: ``scripts/docs`` runs it after the build::

    python docs/_ext/pagecheck.py docs/_build/html --screenshot theory.html=docs/_build/theory.png

For every page of the site (``genindex`` and ``search`` included) it checks that

* the page fits a 1280-pixel window: no sideways scrolling of the whole page (a long
  code line scrolls inside its own block; a table wider than the text column does too,
  and is named in a note);
* every formula was typeset by the bundled MathJax: each ``span.math`` / ``div.math``
  holds an ``mjx-container``, so no raw LaTeX such as ``\\(p \\in \\mathbb{R}^3\\)`` is
  left, and no web font failed to load;
* nothing was requested from outside the site: every URL the page loaded is a
  ``file:`` or ``data:`` one (the browser's network is switched off besides).

The browser is driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``:
JSON messages ending in a NUL byte on file descriptors 3 and 4), so only Python's
standard library is needed.  ``--screenshot PAGE=PNG`` also saves what the window shows.
"""

from __future__ import annotations

import argparse
import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The window the pages must fit (CSS pixels): a common laptop screen.
WINDOW = (1280, 900)
#: Longest wait (seconds) for one page to load and typeset its formulas.
PAGE_TIMEOUT = 60.0
#: Executable names of Chromium tried in turn (Debian's package installs ``chromium``).
BROWSERS = ("chromium", "chromium-browser", "google-chrome")
#: URL schemes a page may load from: the site itself and inline data.
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")
#: Switches that keep the browser from reaching out on its own (updates, sync, QUIC).
QUIET_FLAGS = (
    "--headless",
    "--no-sandbox",  # run as root in CI
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--hide-scrollbars",  # the window is the full 1280 px, as with overlay scrollbars
)

#: Evaluated in each page once it has loaded: waits for MathJax's first typesetting and
#: the web fonts, then measures.
MEASURE = """(async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  await document.fonts.ready;
  const math = [...document.querySelectorAll("span.math, div.math")];
  const raw = math.filter((e) => !e.querySelector("mjx-container"));
  const root = document.documentElement;
  return {
    formulas: math.length,
    raw: raw.slice(0, 3).map((e) => e.textContent.trim().slice(0, 80)),
    rawCount: raw.length,
    fontErrors: [...document.fonts].filter((f) => f.status === "error").map((f) => f.family),
    clippedTables: [...document.querySelectorAll("table")]
      .filter((t) => t.getBoundingClientRect().width > t.parentElement.clientWidth + 1)
      .map((t) => (t.querySelector("th, td") || t).textContent.trim().slice(0, 40)),
    scrollWidth: root.scrollWidth,
    clientWidth: root.clientWidth,
    widest: [...document.querySelectorAll("body *")]
      .filter((e) => e.getBoundingClientRect().right > root.clientWidth + 1)
      .slice(0, 3)
      .map((e) => e.tagName.toLowerCase() + (e.className ? "." + e.className : "")),
  };
})()"""


class DevTools:
    """A headless Chromium driven over ``--remote-debugging-pipe``."""

    def __init__(self, executable: str) -> None:
        self._profile = tempfile.mkdtemp(prefix="pagecheck-")
        to_browser, self._send = os.pipe()
        self._recv, from_browser = os.pipe()

        def fds_3_and_4() -> None:  # the pipe ends the protocol expects, in the child
            a = fcntl.fcntl(to_browser, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_browser, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [executable, *QUIET_FLAGS, "--remote-debugging-pipe"]
        args += [f"--user-data-dir={self._profile}", f"--window-size={WINDOW[0]},{WINDOW[1]}"]
        self._proc = subprocess.Popen(
            [*args, "about:blank"],
            pass_fds=(3, 4),
            preexec_fn=fds_3_and_4,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(to_browser)
        os.close(from_browser)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict] = []

    def close(self) -> None:
        try:
            self._write({"id": 0, "method": "Browser.close"})
            self._proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            self._proc.kill()
            self._proc.wait()
        os.close(self._send)
        os.close(self._recv)
        shutil.rmtree(self._profile, ignore_errors=True)

    def _write(self, message: dict) -> None:
        os.write(self._send, json.dumps(message).encode() + b"\0")

    def _read(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._recv], [], [], left)[0]:
                raise TimeoutError("the browser did not answer in time")
            chunk = os.read(self._recv, 1 << 20)
            if not chunk:
                raise ConnectionError("the browser closed its pipe")
            self._buffer += chunk
        message, _, self._buffer = self._buffer.partition(b"\0")
        return json.loads(message)

    def call(self, method: str, session: str | None = None, **params) -> dict:
        """Send one command and return its result (events met meanwhile are kept)."""
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        self._write(message)
        deadline = time.monotonic() + PAGE_TIMEOUT
        while True:
            reply = self._read(deadline)
            if reply.get("id") != self._next_id:
                self.events.append(reply)
            elif "error" in reply:
                raise RuntimeError(f"{method}: {reply['error'].get('message')}")
            else:
                return reply.get("result", {})

    def wait_for(self, event: str, session: str) -> None:
        deadline = time.monotonic() + PAGE_TIMEOUT
        while True:
            if any(e.get("method") == event and e.get("sessionId") == session for e in self.events):
                return
            self.events.append(self._read(deadline))


def open_tab(browser: DevTools) -> str:
    """A new tab, offline, with the window's size; returns its session id."""
    target = browser.call("Target.createTarget", url="about:blank")["targetId"]
    session = browser.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
    browser.call("Page.enable", session)
    browser.call("Network.enable", session)
    offline = {"offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1}
    browser.call("Network.emulateNetworkConditions", session, **offline)
    width, height = WINDOW
    browser.call(
        "Emulation.setDeviceMetricsOverride",
        session,
        width=width,
        height=height,
        deviceScaleFactor=1,
        mobile=False,
    )
    return session


def check_page(browser: DevTools, session: str, page: Path) -> tuple[dict, list[str]]:
    """Load *page*; return the measurements and the problems found."""
    browser.events.clear()
    browser.call("Page.navigate", session, url=page.resolve().as_uri())
    browser.wait_for("Page.loadEventFired", session)
    reply = browser.call(
        "Runtime.evaluate", session, expression=MEASURE, awaitPromise=True, returnByValue=True
    )
    if "exceptionDetails" in reply:
        return {}, [f"the measuring script failed: {reply['exceptionDetails'].get('text')}"]
    found = reply["result"]["value"]
    problems = []
    if found["scrollWidth"] > found["clientWidth"]:
        problems.append(
            f"the page is {found['scrollWidth']} px wide in a {found['clientWidth']} px window"
            f" (sticking out: {', '.join(found['widest']) or '?'})"
        )
    if found["rawCount"]:
        problems.append(f"{found['rawCount']} formulas not typeset, e.g. {found['raw']}")
    if found["fontErrors"]:
        problems.append(f"fonts failed to load: {sorted(set(found['fontErrors']))}")
    for event in browser.events:
        if event.get("method") == "Network.requestWillBeSent":
            url = event["params"]["request"]["url"]
            if not url.startswith(LOCAL_SCHEMES):
                problems.append(f"requested from outside the site: {url}")
    return found, problems


def find_browser() -> str:
    for name in BROWSERS:
        if path := shutil.which(name):
            return path
    raise SystemExit("pagecheck: no Chromium found (Debian: apt-get install chromium)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="the built HTML directory")
    parser.add_argument(
        "--screenshot",
        action="append",
        default=[],
        metavar="PAGE=PNG",
        help="save what the window shows of PAGE (relative to the site) to PNG",
    )
    args = parser.parse_args(argv)
    pages = sorted(p for p in args.site.rglob("*.html") if "_static" not in p.parts)
    shots = dict(item.split("=", 1) for item in args.screenshot)
    browser = DevTools(find_browser())
    failures, formulas = 0, 0
    try:
        session = open_tab(browser)
        for page in pages:
            name = page.relative_to(args.site).as_posix()
            found, problems = check_page(browser, session, page)
            formulas += found.get("formulas", 0)
            for problem in problems:
                print(f"pagecheck: {name}: {problem}", file=sys.stderr)
            if found.get("clippedTables"):  # scrolled inside their own box: readable
                tables = ", ".join(repr(t) for t in found["clippedTables"])
                print(
                    f"pagecheck: {name}: note: tables wider than the text: {tables}",
                    file=sys.stderr,
                )
            failures += bool(problems)
            if name in shots:
                png = base64.b64decode(browser.call("Page.captureScreenshot", session)["data"])
                Path(shots.pop(name)).write_bytes(png)
    finally:
        browser.close()
    if shots:
        print(f"pagecheck: no such page to screenshot: {', '.join(shots)}", file=sys.stderr)
        failures += 1
    print(
        f"pagecheck: {len(pages) - failures} of {len(pages)} pages fit {WINDOW[0]} px offline,"
        f" {formulas} formulas typeset by the bundled MathJax",
        file=sys.stderr,
    )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
