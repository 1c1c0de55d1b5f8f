"""What a master types, in Debian chromium on the shipped demo cube.

A decimal comma is read as a decimal point and shown so; anything else that is not one number
in the field's range is refused visibly (the box marked, a one-line reason under it, the last
valid value kept and named in the status), never coerced; a value typed without Enter is used
after a short pause; a fuzz list of bad strings goes into every number field.
"""

from __future__ import annotations

import time

import pytest

from support.browser import E2E_MARKS, require_browser

pytestmark = [*E2E_MARKS, pytest.mark.regression]
require_browser()

from playwright.sync_api import expect  # noqa: E402

JS_TITLE = "() => Bokeh.documents[0].get_model_by_name('polar-figure').title.text"
JS_OWN = "() => Array.from(Bokeh.documents[0].get_model_by_name('polar-own').data.text).join()"

FIELDS = ["pg-gm-input", "pg-hs-input", "pg-tp-input", "pg-wave-dir-input",
          "pg-course-input", "pg-speed-input", "pg-caution-input", "pg-danger-input",
          "pg-tolerance-input", "pg-swell-hs-input", "pg-swell-tp-input",
          "pg-swell-dir-input"]
BAD = ["1.2.5", "abc", "1,2,3", "1.5.", "--1", "1e400", "NaN", "inf", "0x10", "12kn", "1 2",
       "1,5.0", "+", ".", "1e2"]
OUT_OF_RANGE = {"pg-course-input": "400", "pg-wave-dir-input": "-10",
                "pg-tolerance-input": "-5", "pg-gm-input": "-1", "pg-hs-input": "0",
                "pg-speed-input": "99", "pg-danger-input": "500", "pg-tp-input": "0.5",
                "pg-caution-input": "0", "pg-swell-hs-input": "-2", "pg-swell-tp-input": "99",
                "pg-swell-dir-input": "361"}


def _rev(page):
    return int(page.locator(".pg-status [data-rev]").first.get_attribute("data-rev"))


def _status(page):
    return page.locator(".pg-status [data-rev]").first.inner_text()


def _type(page, css, text, commit="Tab"):
    box = page.locator(f".{css} input")
    box.fill(text)
    if commit:
        box.press(commit)
    return box


def _wait_rev(page, before, timeout_s=10.0):
    t0 = time.monotonic()
    while _rev(page) <= before:
        if time.monotonic() - t0 > timeout_s:
            raise AssertionError(f"the page did not update (rev {before})")
        time.sleep(0.05)


def _marked(page, css):
    return page.locator(f".{css}").first.evaluate("e => e.classList.contains('pg-invalid')")


def test_decimal_comma_is_read_as_a_point_and_shown_so(demo_page):
    page, errors, external = demo_page
    before = _rev(page)
    box = _type(page, "pg-speed-input", "1,5")
    _wait_rev(page, before)
    page.wait_for_function(f"() => ({JS_OWN})().includes('1.5 kn')")
    assert box.input_value() == "1.5"
    assert not _marked(page, "pg-speed-input") and "refused" not in _status(page)
    before = _rev(page)
    _type(page, "pg-gm-input", "1,75")
    page.wait_for_function(f"() => ({JS_TITLE})().includes('GM 1.75 m')")
    _type(page, "pg-speed-input", "12")
    page.wait_for_function(f"() => ({JS_OWN})().includes('12.0 kn')")
    assert errors == [] and external == [], (errors, external)


def test_a_value_typed_without_enter_is_used_after_a_pause(demo_page):
    page, errors, external = demo_page
    box = _type(page, "pg-gm-input", "2.5", commit=None)
    page.wait_for_function(f"() => ({JS_TITLE})().includes('GM 2.50 m')", timeout=5000)
    assert box.input_value() == "2.5"
    box.press("Tab")
    _type(page, "pg-gm-input", "1.75")
    page.wait_for_function(f"() => ({JS_TITLE})().includes('GM 1.75 m')")
    assert errors == [] and external == [], (errors, external)


@pytest.mark.parametrize("css", FIELDS)
def test_bad_strings_are_refused_visibly_in_every_field(demo_page, css):
    page, errors, external = demo_page
    # a valid starting value, then the fuzz list (a rotating part of it) and the out-of-range
    start = {"pg-swell-hs-input": "", "pg-swell-tp-input": "", "pg-swell-dir-input": "",
             "pg-caution-input": "15", "pg-danger-input": "25",
             "pg-tolerance-input": "10"}.get(css)
    if start is None:
        start = page.locator(f".{css} input").input_value()
    k = FIELDS.index(css)
    cases = [BAD[(k + j) % len(BAD)] for j in range(0, len(BAD), 5)] + [OUT_OF_RANGE[css]]
    if css not in ("pg-swell-hs-input", "pg-swell-tp-input", "pg-swell-dir-input"):
        cases.append("")
    title0 = page.evaluate(JS_TITLE)
    for bad in cases:
        before = _rev(page)
        box = _type(page, css, bad)
        _wait_rev(page, before)
        status = _status(page)
        assert _marked(page, css), (css, bad)
        reason = page.locator(f".{css}-reason").first
        expect(reason).to_contain_text("kept")
        assert f"'{bad.strip()}' refused" in status and "using" in status, (css, bad, status)
        assert box.input_value() == bad, (css, bad)             # never coerced
        assert page.evaluate(JS_TITLE) == title0, (css, bad)    # the page kept its inputs
        assert "nan" not in status.replace(f"'{bad.strip()}'", "").lower(), status
    before = _rev(page)
    _type(page, css, start)
    t0 = time.monotonic()
    while _marked(page, css) and time.monotonic() - t0 < 10:
        time.sleep(0.05)
    assert not _marked(page, css)
    assert "refused" not in _status(page), _status(page)
    assert errors == [] and external == [], (errors, external)
