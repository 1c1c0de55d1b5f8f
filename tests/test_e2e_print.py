"""Print = screen, in Debian chromium on the shipped demo cube.

"Print this view" is downloaded from the page and read back with poppler's pdftotext: every
text the screen shows in the advice, the status and the method, and the label of every element
drawn on the screen's polar (own ship, each option point, each Circ.1228 band, the true courses
round the rim), is in the PDF; the printed wave headings use the screen's and the cube's
convention (180 = head seas).
"""

from __future__ import annotations

import re
import subprocess
import time

import pytest

from support.browser import DOC, E2E_MARKS, INPUT_FIELDS, JS_READY, enter, new_page, \
    require_browser

pytestmark = [*E2E_MARKS, pytest.mark.equivalence]
require_browser({"pdftotext": "poppler-utils"})

from cube_points import point_with_options  # noqa: E402

JS_DRAWN = f"""() => {{
  const g = n => {DOC}.get_model_by_name(n).data;
  const s = g('polar-screening');
  return {{own: Array.from(g('polar-own').text), options: Array.from(g('polar-options').text),
          bands: Array.from(s.text).filter((t, i) => s.alpha[i] > 0 && t),
          compass: Array.from(g('polar-compass').text).filter(t => t)}};
}}"""


def _norm(t):
    return re.sub(r"\s+", " ", t.replace("\u00a0", " ")).strip()


def _rev(page):
    return int(page.locator(".pg-recommendation [data-rev]").first.get_attribute("data-rev"))


def test_printed_view_carries_everything_on_screen(browser, demo_guide, demo_url, tmp_path):
    ini = point_with_options(demo_guide)
    assert ini is not None
    page, errors, external = new_page(browser, accept_downloads=True)
    try:
        page.goto(demo_url)
        page.wait_for_function(JS_READY)
        for css, key in INPUT_FIELDS:
            before = _rev(page)
            enter(page, css, ini[key])
            box = page.locator(f".{css} input")
            t0 = time.monotonic()
            while _rev(page) <= before and box.input_value() != str(ini[key]):
                assert time.monotonic() - t0 < 15
                time.sleep(0.05)
        page.wait_for_function(f"() => {DOC}.get_model_by_name('polar-options').data.x"
                               f".length >= 2")
        time.sleep(0.5)
        screen = {css: page.locator(f".{css} [data-rev], .{css} div").first.inner_text()
                  for css in ("pg-recommendation", "pg-status")}
        method = page.locator(".pg-method div").first.inner_text()
        drawn = page.evaluate(JS_DRAWN)
        assert drawn["own"] and len(drawn["options"]) >= 2 and drawn["compass"]
        with page.expect_download(timeout=60_000) as dl:
            page.locator(".pg-print-view button, .pg-print-view a").first.click()
        pdf = tmp_path / "view.pdf"
        dl.value.save_as(str(pdf))
        text = _norm(subprocess.run(["pdftotext", "-raw", str(pdf), "-"], capture_output=True,
                                    text=True, check=True).stdout)
        missing = []
        for what, block in list(screen.items()) + [("pg-method", method)]:
            for line in block.split("\n"):
                if line.strip() and _norm(line) not in text:
                    missing.append((what, line))
        assert not missing, f"on screen, not in print: {missing[:5]}"
        for kind in ("own", "options", "bands", "compass"):
            for label in drawn[kind]:
                for part in str(label).split("\n"):
                    assert _norm(part) in text, (kind, part)
        # one heading convention: the printed wave headings are the cube's (180 = head seas)
        assert "head seas 0°" not in text and "following seas 180°" not in text
        assert errors == [] and external == [], (errors, external)
    finally:
        page.close()
