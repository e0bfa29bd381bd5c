"""A minimal headless-Chromium driver over the DevTools protocol's pipe transport
(``--remote-debugging-pipe``: the browser reads JSON commands from fd 3 and writes replies and
events to fd 4, each message ended by a NUL byte).  Used by the viewer's tests, its benchmark
and the README screenshot; needs only a ``chromium`` (or ``google-chrome``) executable.

    with Browser() as b:
        page = b.open("file:///.../view.html")
        page.wait_for("document.body.dataset.frame !== undefined")
        print(page.eval("document.body.dataset.mcs"), page.console_errors)
"""
from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time

NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium():
    """Path of a Chromium executable ($CPM_CHROMIUM first), or None."""
    env = os.environ.get("CPM_CHROMIUM")
    if env:
        return env if os.path.exists(env) else shutil.which(env)
    for n in NAMES:
        p = shutil.which(n)
        if p:
            return p
    return None


class BrowserError(RuntimeError):
    pass


class Page:
    def __init__(self, browser, session_id):
        self.b = browser
        self.sid = session_id
        self.console_errors: list[str] = []
        self.console: list[str] = []

    def send(self, method, timeout=60.0, **params):
        return self.b.send(method, params, session_id=self.sid, timeout=timeout)

    def eval(self, expression, timeout=60.0, await_promise=False):
        r = self.send("Runtime.evaluate", timeout=timeout, expression=expression, returnByValue=True,
                      awaitPromise=await_promise)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise BrowserError(f"page exception: {d.get('exception', {}).get('description') or d.get('text')}")
        return r["result"].get("value")

    def wait_for(self, expression, timeout=60.0, poll=0.02):
        """Poll until ``expression`` is truthy; returns its value."""
        t_end = time.monotonic() + timeout
        while True:
            try:
                v = self.eval(expression)
            except BrowserError as e:          # e.g. document.body still null while loading
                if "page exception" not in str(e):
                    raise
                v = None
            if v:
                return v
            if time.monotonic() > t_end:
                raise BrowserError(f"timed out after {timeout} s waiting for {expression!r}; "
                                   f"console errors: {self.console_errors}")
            self.b.pump(poll)

    def screenshot(self, path, clip=None):
        params = {"format": "png"}
        if clip:
            params["clip"] = dict(clip, scale=1)
        r = self.send("Page.captureScreenshot", **params)
        with open(path, "wb") as f:
            f.write(base64.b64decode(r["data"]))

    def _event(self, msg):
        m, p = msg.get("method"), msg.get("params", {})
        if m == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            self.console.append(f"{p.get('type')}: {text}")
            if p.get("type") in ("error", "assert"):
                self.console_errors.append(text)
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            self.console_errors.append(d.get("exception", {}).get("description") or d.get("text", "exception"))
        elif m == "Log.entryAdded":
            e = p.get("entry", {})
            if e.get("level") == "error":
                self.console_errors.append(f"{e.get('source')}: {e.get('text')}")


class Browser:
    def __init__(self, executable=None, width=1400, height=1000):
        exe = executable or find_chromium()
        if not exe:
            raise BrowserError("no chromium executable found (install Debian's chromium package, or set "
                               "CPM_CHROMIUM)")
        self.profile = tempfile.mkdtemp(prefix="cpm-chromium-")
        r_cmd, w_cmd = os.pipe()        # we write commands -> browser fd 3
        r_ev, w_ev = os.pipe()          # browser fd 4 -> we read
        args = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--no-first-run", "--no-default-browser-check", "--remote-debugging-pipe",
                f"--user-data-dir={self.profile}", f"--window-size={width},{height}", "about:blank"]

        def child():                    # in the child, before exec: its ends onto fds 3 and 4
            import fcntl
            a = fcntl.fcntl(r_cmd, fcntl.F_DUPFD, 10)     # out of the way of 3/4 first
            b = fcntl.fcntl(w_ev, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)                                 # dup2 makes them inheritable
            os.dup2(b, 4)

        # close_fds=False: CPython closes fds after preexec_fn, which would take 3 and 4 too; the
        # pipes' own fds are non-inheritable (PEP 446), so only 0-4 reach chromium
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, preexec_fn=child, close_fds=False)
        # the child holds its ends; close ours of them
        os.close(r_cmd)
        os.close(w_ev)
        self.wfd, self.rfd = w_cmd, r_ev
        os.set_blocking(self.rfd, False)
        self.buf = b""
        self.next_id = 0
        self.replies: dict[int, dict] = {}
        self.pages: dict[str, Page] = {}

    # -- transport
    def _read(self, timeout):
        import select
        r, _, _ = select.select([self.rfd], [], [], timeout)
        if not r:
            return
        try:
            chunk = os.read(self.rfd, 1 << 20)
        except BlockingIOError:
            return
        if not chunk:
            raise BrowserError("chromium exited")
        self.buf += chunk
        while b"\0" in self.buf:
            raw, self.buf = self.buf.split(b"\0", 1)
            msg = json.loads(raw)
            if "id" in msg:
                self.replies[msg["id"]] = msg
            else:
                page = self.pages.get(msg.get("sessionId"))
                if page is not None:
                    page._event(msg)

    def pump(self, seconds):
        t_end = time.monotonic() + seconds
        while True:
            left = t_end - time.monotonic()
            if left <= 0:
                return
            self._read(left)

    def send(self, method, params=None, session_id=None, timeout=60.0):
        self.next_id += 1
        mid = self.next_id
        msg = {"id": mid, "method": method, "params": params or {}}
        if session_id:
            msg["sessionId"] = session_id
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self.wfd, data)
            data = data[n:]
        t_end = time.monotonic() + timeout
        while mid not in self.replies:
            if time.monotonic() > t_end:
                raise BrowserError(f"no reply to {method} within {timeout} s")
            if self.proc.poll() is not None:
                raise BrowserError(f"chromium exited (status {self.proc.returncode})")
            self._read(0.05)
        r = self.replies.pop(mid)
        if "error" in r:
            raise BrowserError(f"{method}: {r['error'].get('message')}")
        return r.get("result", {})

    # -- pages
    def open(self, url, width=None, height=None) -> Page:
        tid = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = self.send("Target.attachToTarget", {"targetId": tid, "flatten": True})["sessionId"]
        page = Page(self, sid)
        self.pages[sid] = page
        page.send("Runtime.enable")
        page.send("Log.enable")
        page.send("Page.enable")
        if width and height:
            page.send("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1,
                      mobile=False)
        page.send("Page.navigate", url=url)
        return page

    def close(self):
        try:
            if self.proc.poll() is None:
                try:
                    self.send("Browser.close", timeout=5)
                except BrowserError:
                    pass
                try:
                    self.proc.wait(5)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
        finally:
            for fd in (self.wfd, self.rfd):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
