"""'Assess this sea now' and the roll time history in Debian chromium on the shipped demo cube.

The live model is ready when the page is (prepared in the background at server start) and the
page says so; a press shows a progress line with the points done and the elapsed time; every
option is assessed; the result explains in one line why it may differ from the polar and does
not repeat the zone rule; the time history covers the cube's own warm-up plus exposure. Timing
goals are a benchmark's (benchmarks/bench_live.py), not asserted here.
"""

from __future__ import annotations

import re
import time

import pytest

from support.browser import E2E_MARKS, INPUT_FIELDS, enter, require_browser

pytestmark = [*E2E_MARKS, pytest.mark.regression, pytest.mark.slow]
require_browser()

from playwright.sync_api import expect  # noqa: E402

from cube_points import point_with_options  # noqa: E402


@pytest.fixture(scope="module")
def live_page(demo_guide, demo_page):
    guide = demo_guide
    if not guide.attrs.get("ship_path") and not guide.attrs.get("ship_key"):
        pytest.skip("the demo cube names no ship: no live assessment")
    return (*demo_page, guide)


def test_assess_now_progress_options_and_explanation(live_page):
    page, errors, external, guide = live_page
    ini = point_with_options(guide)
    assert ini is not None, "the demo cube has no point with two options"
    # the model is prepared in the background from server start; the page says when it's ready
    expect(page.locator(".pg-live-ready")).to_contain_text("ready", timeout=120_000)
    for css, key in INPUT_FIELDS:
        enter(page, css, ini[key])
    expect(page.locator(".pg-recommendation")).to_contain_text("Smallest changes")
    n_opts = page.evaluate("() => Bokeh.documents[0].get_model_by_name('polar-options')"
                           ".data.x.length")
    assert n_opts >= 2
    page.locator(".pg-assess-now button").click()
    running = page.locator(".pg-live-result [data-live='running']")
    running.wait_for(timeout=10_000)
    lines = set()
    t0 = time.monotonic()
    done = page.locator(".pg-live-result [data-live='done']")
    while done.count() == 0:
        if running.count():
            try:
                lines.add(running.first.inner_text(timeout=1000))
            except Exception:  # replaced between count and read
                pass
        assert time.monotonic() - t0 < 180, f"no result; progress seen: {lines}"
        time.sleep(0.3)
    assert any(re.search(r"\d+ of \d+ points done, \d+ s elapsed", x) for x in lines), lines
    text = done.first.inner_text()
    assert "LIVE ASSESSMENT (simulated now, not from the cube)" in text
    assert "NOT ASSESSED" not in text, text                     # every option assessed
    assert text.count("option ") >= min(n_opts, 4), text
    assert "Why it may differ from the polar" in text and "exact GM" in text
    assert "zone rule" not in text.lower() and "Zone rule" not in text
    assert errors == [] and external == [], (errors, external)


def test_time_history_covers_the_cubes_warm_up_and_exposure(live_page):
    page, errors, external, guide = live_page
    page.get_by_text("Loading office what-if").click()
    page.locator(".pg-history-button button").click()
    note = page.locator(".pg-history-note")
    expect(note).to_contain_text("ONE REALISATION", timeout=120_000)
    text = page.locator(".pg-history-note [data-history]").first.inner_text()
    warm = float(guide.attrs.get("warmup_s", 0.0))
    exposure_h = float(guide.attrs.get("exposure_s", 3600.0)) / 3600.0
    assert f"{warm:g} s warm-up" in text and f"{exposure_h:g} h exposure" in text, text
    t_end = page.evaluate("() => { const d = Bokeh.documents[0].get_model_by_name("
                          "'history-line').data_source.data.t; return d[d.length - 1]; }")
    capsized = "CAPSIZED" in text
    assert capsized or t_end >= warm + 3600 * exposure_h - 5, (t_end, text)
    page.get_by_text("Bridge", exact=True).click()
    assert errors == [] and external == [], (errors, external)
