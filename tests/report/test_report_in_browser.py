"""The calibration report in a real headless browser (Debian's chromium, selenium).

The test fails if any element is wider than a 1280 px viewport (outside a box that scrolls
it) or any internal link is dead. The committed reports/calibration_report.html predates the
scrolling tables (its Table 3 is 1611 px wide), so its width check is an expected failure
until the next republish (strict: it fails once the refreshed report fits, as a reminder to
drop the mark); its links are checked now. A freshly rendered report is checked in
tests/workflow/test_workflow.py::test_the_fresh_report_fits_a_1280px_browser.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from browser import VIEWPORT, assert_page_fits, chromium, measure  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
COMMITTED = [REPO / "reports" / "calibration_report.html", REPO / "reports" / "calibration_report_seed2.html"]


@pytest.fixture(scope="module")
def driver():
    with chromium() as d:
        yield d


def test_the_checks_catch_a_wide_element_and_a_dead_link(driver, tmp_path):
    """The measurement itself: a 1600 px table outside a scroll box and a link to a missing
    anchor are found; the same table inside a scrolling box, and a live anchor, are not."""
    bad = tmp_path / "bad.html"
    bad.write_text('<html><body><table style="width:1600px"><tr><td>x</td></tr></table>'
                   '<a href="#nowhere">x</a><a href="missing.html">y</a></body></html>')
    got = measure(driver, bad)
    assert got["viewport"] == VIEWPORT[0]
    assert got["scrollWidth"] >= 1600 and any(t == "table" for t, *_ in got["overflowing"])
    assert got["dead_links"] == ["#nowhere", "missing.html"]
    good = tmp_path / "good.html"
    good.write_text('<html><body><div style="overflow-x:auto"><table style="width:1600px"><tr><td>x</td></tr>'
                    '</table></div><p id="here"><a href="#here">x</a><a href="bad.html">y</a></p></body></html>')
    assert_page_fits(driver, good)


@pytest.mark.parametrize("page", COMMITTED, ids=lambda p: p.name)
def test_the_committed_reports_have_no_dead_link(driver, page):
    got = measure(driver, page)
    assert not got["dead_links"], got["dead_links"]
    assert got["viewport"] == VIEWPORT[0]


@pytest.mark.parametrize("page", [
    COMMITTED[0],
    pytest.param(COMMITTED[1], marks=pytest.mark.xfail(
        strict=True, reason="the second seed's report was rendered before the scrolling tables (Table 3 is "
                            "1611 px); refreshed when that seed is republished, then drop this mark")),
], ids=lambda p: p.name)
def test_the_committed_reports_fit_a_1280px_viewport(driver, page):
    assert_page_fits(driver, page)
