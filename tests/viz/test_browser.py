"""playback.html, and the live `drake-launch play` server, in a real headless Chromium.

A real 3 s run of scenario 1 (the module slides about 10 m down the ramp) is written with
`drake-launch run --playback`. Its playback.html is opened from the file system in
Debian's Chromium, driven by Selenium through Debian's chromedriver. The test waits for
the scene (the animation loaded and playing), then pauses it and seeks it through the
page's Meshcat viewer to t = 0.2 s and t = 2.5 s, and from the screenshots checks that

- the module's orange is drawn (and is the module's: hiding the module removes it),
- its pixel centroid moved to the right (aft, +x_W) by a clear margin between the two
  instants,
- the page made no network request and opened no websocket (self-contained).

Then `drake-launch play` serves the same folder on localhost and the live page shows the
module too. Screenshots are left in the test's temporary folder.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request

import numpy as np
import pytest

from tests.helpers import serving
from tests.viz.conftest import CLI

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"

T_EARLY, T_LATE = 0.2, 2.5  # [s] the module is on the ramp at both, 8 m apart
MIN_MODULE_PIXELS = 800
MIN_SHIFT_PX = 80  # the module moves ~8 m; the scene is ~60 m across 1024 px


def _chromium_or_skip():
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if shutil.which(p) is None]
    if missing:
        reason = (f"{', '.join(missing)} not installed: apt-get install -y chromium "
                  "chromium-driver (.ci/run does)")
        if os.environ.get("CI"):
            pytest.fail(f"CI must install the browser: {reason}")
        pytest.skip(reason)


@contextlib.contextmanager
def chromium():
    """Headless Chromium under Selenium, with a fresh profile and its network log."""
    _chromium_or_skip()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    profile = tempfile.mkdtemp(prefix="drake_launch_chromium_")
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync",
                "--enable-unsafe-swiftshader",  # software WebGL, for trusted local pages
                f"--user-data-dir={profile}", "--window-size=1024,768"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        driver.set_page_load_timeout(60)
        driver.set_script_timeout(30)
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def _wait_for_scene(driver, timeout=30.0):
    """Wait until the page has loaded the animation (the last command of the scene)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if driver.execute_script("return typeof viewer !== 'undefined' && "
                                 "viewer.animator.actions.length > 0"):
            return
        time.sleep(0.1)
    pytest.fail(f"the Meshcat scene did not load within {timeout} s; browser log: "
                f"{driver.get_log('browser')[-5:]}")


def _frame_at(driver, t: float) -> np.ndarray:
    """Screenshot (h, w, 3) in [0, 1] with the animation paused at time t [s]."""
    from PIL import Image

    driver.execute_script("viewer.animator.pause(); viewer.animator.seek(arguments[0]);", t)
    # Two animation frames: the seek marks the scene dirty, the next frame renders it.
    driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "requestAnimationFrame(() => requestAnimationFrame(() => done()));")
    png = driver.get_screenshot_as_png()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), float) / 255.0


def orange_mask(img: np.ndarray) -> np.ndarray:
    """Pixels of the module's orange under Meshcat's lights: red the largest channel,
    saturated, hue 8°..40° (the pontoon's yellow is ~52°, the ramp, ship, water and sky
    are blue or grey)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    mx, mn = img.max(axis=-1), img.min(axis=-1)
    chroma = mx - mn
    sat = np.divide(chroma, mx, out=np.zeros_like(mx), where=mx > 0)
    hue = 60.0 * np.divide(g - b, chroma, out=np.zeros_like(mx), where=chroma > 0)
    return (r >= mx) & (mx > 0.15) & (sat > 0.7) & (hue > 8.0) & (hue < 40.0)


def _centroid(mask: np.ndarray) -> np.ndarray:
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean(), ys.mean()])


def _save(img: np.ndarray, path):
    from PIL import Image

    Image.fromarray((img * 255).round().astype(np.uint8)).save(path)


def _requests(driver) -> list[str]:
    """URLs of the requests and websockets the page opened since the last call."""
    urls = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg["method"] == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
        elif msg["method"] == "Network.webSocketCreated":
            urls.append(msg["params"]["url"])
    return urls


@pytest.mark.slow
def test_playback_html_shows_the_module_moving(recorded_run, tmp_path):
    page = recorded_run / "playback.html"
    assert page.is_file()
    with chromium() as browser:
        _requests(browser)  # drop what the browser did before the page
        browser.get(page.as_uri())
        _wait_for_scene(browser)
        assert browser.execute_script("return viewer.animator.playing") is True  # autoplay
        assert browser.execute_script("return viewer.animator.duration") == pytest.approx(
            3.0, abs=0.05)
        early, late = _frame_at(browser, T_EARLY), _frame_at(browser, T_LATE)
        # The orange is the module's: with the module hidden none is left.
        browser.execute_script("viewer.handle_command({type: 'set_property', "
                               "path: '/drake_launch/module', property: 'visible', "
                               "value: false});")
        hidden = _frame_at(browser, T_LATE)
        remote = [u for u in _requests(browser)
                  # (chrome-untrusted: is the browser's own new-tab page, not the playback)
                  if not u.startswith(("file:", "data:", "blob:", "chrome:", "about:",
                                       "chrome-untrusted:"))]
    _save(early, tmp_path / "playback_early.png")
    _save(late, tmp_path / "playback_late.png")
    m_early, m_late = orange_mask(early), orange_mask(late)
    assert m_early.sum() > MIN_MODULE_PIXELS, f"module not drawn at t = {T_EARLY} s"
    assert m_late.sum() > MIN_MODULE_PIXELS, f"module not drawn at t = {T_LATE} s"
    shift = _centroid(m_late) - _centroid(m_early)
    assert shift[0] > MIN_SHIFT_PX, f"module centroid moved by {shift} px"
    assert shift[1] > 0  # and down the ramp (screen y grows downwards)
    assert orange_mask(hidden).sum() < 0.01 * m_late.sum()
    assert not remote, f"the page loaded {remote[:5]}"


@pytest.mark.slow
def test_play_serves_the_run_live(recorded_run, tmp_path):
    with serving(recorded_run) as url:
        assert url.startswith("http://localhost:")
        with urllib.request.urlopen(url, timeout=10) as r:
            assert r.status == 200 and b"MeshCat" in r.read()
        # The browser is closed before the server stops: Drake's Meshcat waits for the
        # idle connections of an open browser to time out (about 10 s) when it exits.
        with chromium() as browser:
            browser.get(url)
            _wait_for_scene(browser)
            img = _frame_at(browser, T_LATE)
        _save(img, tmp_path / "play_live.png")
        assert orange_mask(img).sum() > MIN_MODULE_PIXELS


@pytest.mark.slow
def test_run_playback_forces_writes_arrows(tmp_path):
    """--playback-forces draws both arrows (magenta contact, green hydrodynamic) into
    playback.html (a 0.5 s run: the module is still on the ramp)."""
    out = tmp_path / "o"
    p = subprocess.run([*CLI, "run", str(_scenario1()), "--set", "simulation.duration=0.5",
                        "--out", str(out), "--no-progress", "--no-figures",
                        "--playback-forces"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    html = (out / "playback.html").read_text()
    from tests.viz.conftest import decode_static_html, scene_objects

    objects = scene_objects(decode_static_html(html))
    assert {"/drake_launch/forces/contact/shaft/body",
            "/drake_launch/forces/hydrodynamic/shaft/body"} <= set(objects)


def _scenario1():
    from tests.conftest import SCENARIO1

    return SCENARIO1
