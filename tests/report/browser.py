"""A headless Chromium (selenium) that measures a rendered HTML page: what is wider than the
viewport and which internal links are dead. Shared by tests/report/test_report_in_browser.py
(the committed report) and tests/workflow/test_workflow.py (a freshly rendered one).

Chromium as root needs --no-sandbox; every session gets a fresh --user-data-dir.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from contextlib import contextmanager
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
VIEWPORT = (1280, 900)  # px; the width every element must fit in
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--no-first-run"]

# window.innerWidth is the viewport (1280 px); its content width (clientWidth) leaves out a
# vertical scroll bar, and that is what every element must fit in.
# Elements that stick out of the viewport and are not inside a box that scrolls (or clips)
# them: [tag, id/class, width px, right edge px]. A table inside div.tablebox is fine; the
# page itself must not scroll sideways either (scrollWidth of the document).
_OVERFLOW_JS = """
const vw = document.documentElement.clientWidth;
function clipped(el) {
  for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
    const ox = getComputedStyle(p).overflowX;
    if ((ox === 'auto' || ox === 'scroll' || ox === 'hidden') && p.getBoundingClientRect().right <= vw + 0.5) return true;
  }
  return false;
}
const bad = [];
for (const el of document.body.querySelectorAll('*')) {
  const r = el.getBoundingClientRect();
  if (r.width === 0 && r.height === 0) continue;
  if ((r.right > vw + 0.5 || r.left < -0.5) && !clipped(el)) {
    bad.push([el.tagName.toLowerCase(), el.id || el.className || '', Math.round(r.width), Math.round(r.right)]);
  }
}
return {viewport: window.innerWidth, content: vw, scrollWidth: document.documentElement.scrollWidth,
        overflowing: bad.slice(0, 50), count: bad.length};
"""

# Every <a href>: "#x" must name an element; a relative path must exist beside the page.
_LINKS_JS = """
return Array.from(document.querySelectorAll('a[href]')).map(a => [a.getAttribute('href'), a.href]);
"""


def ensure_chromium() -> None:
    """Install chromium/chromium-driver when missing (root), else skip the test."""
    if shutil.which("chromium") and shutil.which("chromedriver"):
        return
    if os.geteuid() != 0:
        pytest.skip("needs chromium and chromedriver (tests/report/install_chromium.sh installs them as root)")
    done = subprocess.run(["bash", str(HERE / "install_chromium.sh")], capture_output=True, text=True, timeout=900)
    if done.returncode != 0:
        pytest.fail(f"install_chromium.sh exit {done.returncode}:\n{done.stdout}\n{done.stderr}", pytrace=False)


@contextmanager
def chromium():
    """A selenium Chrome driver on Debian's chromium, headless, with a fresh profile."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    ensure_chromium()
    profile = tempfile.mkdtemp(prefix="plugcal-chromium-")
    opts = webdriver.ChromeOptions()
    opts.binary_location = shutil.which("chromium")
    for flag in CHROMIUM_FLAGS + [f"--user-data-dir={profile}", f"--window-size={VIEWPORT[0]},{VIEWPORT[1]}"]:
        opts.add_argument(flag)
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=opts)
    try:
        driver.set_page_load_timeout(120)
        # the viewport, not the window, is 1280 px wide (window chrome differs between versions)
        driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": VIEWPORT[0], "height": VIEWPORT[1], "deviceScaleFactor": 1, "mobile": False})
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def measure(driver, page: Path) -> dict:
    """Load ``page`` and return ``{"viewport", "content", "scrollWidth", "overflowing", "count",
    "dead_links"}`` (widths in CSS px; ``content`` is the viewport less a vertical scroll bar)."""
    page = Path(page).resolve()
    driver.get(page.as_uri())
    out = driver.execute_script(_OVERFLOW_JS)
    dead = []
    for href, absolute in driver.execute_script(_LINKS_JS):
        if href.startswith("#"):
            if not href[1:] or not driver.execute_script("return document.getElementById(arguments[0]) !== null", href[1:]):
                dead.append(href)
        elif href.startswith(("http://", "https://", "mailto:")):
            dead.append(href)  # the report is self-contained: no link may leave it
        elif absolute.startswith("file://"):
            target = Path(absolute[len("file://"):].split("#")[0])
            if not target.exists():
                dead.append(href)
        else:
            dead.append(href)
    out["dead_links"] = dead
    return out


def assert_page_fits(driver, page: Path) -> dict:
    """Fail if anything on ``page`` is wider than the viewport or any internal link is dead."""
    got = measure(driver, page)
    assert got["viewport"] == VIEWPORT[0], got["viewport"]
    assert not got["dead_links"], f"dead links in {page}: {got['dead_links']}"
    assert got["scrollWidth"] <= got["content"] and not got["overflowing"], (
        f"{page}: page {got['scrollWidth']} px wide in a {got['viewport']} px viewport ({got['content']} px inside "
        f"the scroll bar); "
        f"{got['count']} elements stick out (tag, id/class, width, right edge): {got['overflowing'][:10]}")
    return got
