"""Fixtures for the browser tests of the web app (issue 15).

The tests drive the pages built by `make web` in headless Chromium through selenium. They need:
  INSHAPE_WEB_DIR  the built site (build/web: index.html, crane.html, inshape.js, inshape.wasm, vendor/)
  INSHAPE_CLI      the native command (build/bin/inshape), the reference for the designer's numbers
and Debian's chromium, chromium-driver and python3-selenium. Anything missing skips with the reason.
A local http server on 127.0.0.1 (a free port) serves INSHAPE_WEB_DIR for the session only.
"""
import functools
import http.server
import json
import os
import shutil
import subprocess
import threading
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def _web_dir():
    d = os.environ.get("INSHAPE_WEB_DIR")
    if not d:
        pytest.skip("INSHAPE_WEB_DIR is not set (make web-test sets it to build/web)")
    d = Path(d)
    missing = [f for f in ("index.html", "crane.html", "inshape.js", "inshape.wasm",
                           "vendor/uPlot.iife.min.js") if not (d / f).is_file()]
    if missing:
        pytest.skip(f"INSHAPE_WEB_DIR={d} lacks {', '.join(missing)} (run make web)")
    return d


@pytest.fixture(scope="session")
def web_dir():
    return _web_dir()


@pytest.fixture(scope="session")
def cli():
    c = os.environ.get("INSHAPE_CLI")
    if not c or not os.access(c, os.X_OK):
        pytest.skip("INSHAPE_CLI is not set to the inshape command (make web-test sets it to build/bin/inshape)")
    return c


@pytest.fixture(scope="session")
def cli_design(cli):
    """`inshape design SPEC FLAGS... --json` as a dict (cached)."""
    @functools.lru_cache(maxsize=None)
    def run(spec, *flags):
        out = subprocess.run([cli, "design", spec, *flags, "--json"], capture_output=True, text=True, timeout=60)
        assert out.returncode == 0, f"inshape design {spec} {' '.join(flags)}: {out.stderr}"
        return json.loads(out.stdout)
    return run


class _Quiet(http.server.SimpleHTTPRequestHandler):
    """Serves the site as docs/web.md tells a server to: a file with a precompressed FILE.gz beside it
    (scripts/build-web writes them) goes out gzip-encoded to a browser that accepts gzip."""
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    def send_head(self):
        path = self.translate_path(self.path.split("?", 1)[0].split("#", 1)[0])
        gz = path + ".gz"
        if ("gzip" in self.headers.get("Accept-Encoding", "") and os.path.isfile(path)
                and os.path.isfile(gz) and os.path.getmtime(gz) >= os.path.getmtime(path)):
            f = open(gz, "rb")
            self.send_response(200)
            self.send_header("Content-Type", self.guess_type(path))
            self.send_header("Content-Encoding", "gzip")
            self.send_header("Vary", "Accept-Encoding")
            self.send_header("Content-Length", str(os.fstat(f.fileno()).st_size))
            self.end_headers()
            return f
        return super().send_head()

    def log_message(self, *args):
        pass


@pytest.fixture(scope="session")
def server(web_dir):
    handler = functools.partial(_Quiet, directory=str(web_dir))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture(scope="session")
def driver(server):
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.skip("python3-selenium is not installed (scripts/install-deps installs it)")
    chrome = shutil.which("chromium") or shutil.which("chromium-browser")
    chromedriver = shutil.which("chromedriver") or "/usr/bin/chromedriver"
    if not chrome or not os.access(chromedriver, os.X_OK):
        pytest.skip("chromium and chromium-driver are not installed (scripts/install-deps installs them)")
    opts = webdriver.ChromeOptions()
    opts.binary_location = chrome
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1000", "--force-device-scale-factor=1", "--hide-scrollbars"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service(chromedriver), options=opts)
    d.set_script_timeout(60)
    yield d
    d.quit()


def console_errors(driver):
    """Console messages of level SEVERE since the last call (the log is drained on read)."""
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def open_page(driver, url, timeout=30):
    """Load a page and wait until its app is up (window.inshapeApp) or it showed a fatal message."""
    driver.get("about:blank")
    driver.get_log("browser")  # drop messages of the previous page
    driver.get(url)
    t0 = time.time()
    while time.time() - t0 < timeout:
        ready = driver.execute_script(
            "return window.inshapeApp ? 'ok' : (document.getElementById('fatal') ? "
            "document.getElementById('fatal').innerText : null)")
        if ready == "ok":
            return
        if ready:
            raise AssertionError(f"{url} failed to start: {ready}")
        time.sleep(0.05)
    raise AssertionError(f"{url}: window.inshapeApp did not appear in {timeout} s")


def app_state(driver):
    return driver.execute_script("return window.inshapeApp.state()")


def wait_for(driver, predicate, timeout=20, what="condition"):
    t0 = time.time()
    while True:
        s = app_state(driver)
        if predicate(s):
            return s
        if time.time() - t0 > timeout:
            raise AssertionError(f"timed out waiting for {what}; state: {json.dumps(s)[:2000]}")
        time.sleep(0.05)


def screenshot_path(name):
    # Next to the built pages by default, so a test run leaves the checkout clean;
    # `make web-screenshots` points this at docs/images to refresh the README's pictures.
    default = Path(os.environ.get("INSHAPE_WEB_DIR", REPO / "build" / "web")).parent / "web-screenshots"
    d = Path(os.environ.get("INSHAPE_SCREENSHOT_DIR", default))
    d.mkdir(parents=True, exist_ok=True)
    return str(d / name)


# Phone, tablet and desktop sizes (CSS pixels) for the responsive tests; the phone and tablet with
# touch emulation (Chromium's mobile emulation through CDP, in the one shared browser session).
PHONE = (390, 844)
SIZES = {"phone-360": (360, 740), "phone-390": PHONE, "phone-430": (430, 932), "tablet": (820, 1180),
         "desktop": (1400, 1000)}


def emulate(driver, width, height, touch=True):
    mobile = width < 1000
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 2 if mobile else 1, "mobile": mobile})
    driver.execute_cdp_cmd("Emulation.setTouchEmulationEnabled", {"enabled": touch, "maxTouchPoints": 5})


def clear_emulation(driver):
    driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
    driver.execute_cdp_cmd("Emulation.setTouchEmulationEnabled", {"enabled": False})


def horizontal_overflow(driver):
    """How far the page is wider than the viewport [CSS px] (0: no horizontal scroll)."""
    return driver.execute_script(
        "const d = document.documentElement;"
        "return Math.max(d.scrollWidth, document.body.scrollWidth) - d.clientWidth;")


def center_of(driver, css):
    """The viewport coordinates of an element's centre, scrolled into view first."""
    return driver.execute_script(
        "const e = document.querySelector(arguments[0]); e.scrollIntoView({block: 'center'});"
        "const r = e.getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2];", css)


def touches(driver, kind, points):
    """A CDP touch event, points [(id, x, y)]: touchStart with every finger down (the new ones are
    pressed), touchMove with the fingers that move, touchEnd with the fingers that lift (Chromium 156:
    the others stay down). Chromium turns each changed finger into pointer events of type touch."""
    driver.execute_cdp_cmd("Input.dispatchTouchEvent", {
        "type": kind, "touchPoints": [{"x": x, "y": y, "id": i, "radiusX": 4, "radiusY": 4} for i, x, y in points]})
