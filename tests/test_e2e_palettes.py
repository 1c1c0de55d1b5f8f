"""The bridge page in day, dusk and night, measured in Debian chromium on the shipped demo cube.

Every visible text element has a contrast of at least 7:1 against the background it is rendered
on (computed in the browser from the computed styles, the shadow roots included; for the text
Bokeh draws on its canvases, the figure's configured text colours against its background); the
night page has no large light area; the headline is coloured by its zone; at 1280 x 800 nothing
is cut off and there is no horizontal scroll, and 1920 x 1080 gives the text the extra width.
Any page error and any request beyond the page's own server fail a test.
"""

from __future__ import annotations

import functools
import time

import pytest

from support.browser import E2E_MARKS, INPUT_FIELDS, enter, require_browser, set_palette

pytestmark = [*E2E_MARKS, pytest.mark.regression]
require_browser()

from polarguide.dashboard import audit  # noqa: E402
from polarguide.dashboard.theme import THEMES  # noqa: E402


@functools.lru_cache(maxsize=1)
def _danger_point():
    """Inputs (GM, Hs, Tp, course, speed; waves from 000) with the own ship in danger."""
    from polarguide.cube.query import load_guide
    from polarguide.risk.zones import DANGER

    g = load_guide("demo")
    ld = g.loadings[0]
    thr = g.thresholds(ld)
    for gm in g.gm_m[:3]:
        for hs in g.hs_m[len(g.hs_m) // 2:]:
            for tp in g.tp_s:
                s = g.query(ld, gm, hs, tp, thr)
                for v in (6.0, 9.0, 12.0):
                    for mu in (180.0, 0.0):
                        if int(s.zone_at(v, mu)) == DANGER:
                            course = 0.0 if mu == 180.0 else 180.0
                            return float(gm), float(hs), float(tp), course, v
    return None


@pytest.fixture(scope="module")
def danger_page(demo_page):
    """One page at 1280 x 800 with the own ship in danger (the most colours on screen)."""
    page = demo_page[0]
    pt = _danger_point()
    assert pt is not None, "the demo cube has no danger point"
    for (css, _), v in zip(INPUT_FIELDS, pt):
        enter(page, css, v)
    page.wait_for_function("() => Bokeh.documents[0].get_model_by_name('polar-meta').data"
                           ".own_zone[0] === 'danger'")
    time.sleep(0.5)
    return demo_page


@pytest.mark.parametrize("palette", ["day", "dusk", "night"])
def test_every_text_has_7_to_1_contrast(danger_page, palette):
    page, errors, external = danger_page
    set_palette(page, palette)
    items = page.evaluate(audit.JS_CONTRAST)
    assert len([d for d in items if d["where"] == "dom"]) > 30     # the walk saw the page
    assert any(d["where"] == "canvas" for d in items)
    assert any("DANGER" in d["text"] for d in items)
    bad = [d for d in items if d["ratio"] < audit.MIN_CONTRAST]
    assert not bad, f"{palette}: text below {audit.MIN_CONTRAST:g}:1: {audit.worst(bad, 8)}"
    assert errors == [] and external == [], (errors, external)


def test_night_is_dim_and_headline_coloured_by_zone(danger_page):
    page, errors, external = danger_page
    set_palette(page, "night")
    light = page.evaluate(audit.JS_LIGHT_AREAS)
    assert light == [], f"light areas on the night page: {light[:5]}"
    head = page.locator(".pg-recommendation .pg-headline").first
    head.wait_for()
    colour_js = "e => getComputedStyle(e.querySelector('b') || e).color"
    body_js = "e => getComputedStyle(e).color"
    want = page.evaluate("(c) => { const s = document.createElement('span'); "
                         "s.style.color = c; document.body.appendChild(s); "
                         "const v = getComputedStyle(s).color; s.remove(); return v; }",
                         THEMES["night"].zone_text[2])
    colour = head.evaluate(colour_js)
    body = page.locator(".pg-status [data-rev]").first.evaluate(body_js)
    assert colour == want and colour != body, (colour, want, body)
    for name in ("day", "dusk"):
        set_palette(page, name)
        c = head.evaluate(colour_js)
        b = page.locator(".pg-status [data-rev]").first.evaluate(body_js)
        assert c != b, (name, c, b)
    assert errors == [] and external == [], (errors, external)


@pytest.mark.parametrize("size", [(1280, 800), (1920, 1080)])
def test_layout_fits_the_screen(danger_page, size):
    page, errors, external = danger_page
    w, h = size
    page.set_viewport_size({"width": w, "height": h})
    time.sleep(1.0)
    lay = page.evaluate(audit.JS_LAYOUT)
    assert lay["scroll_width"] <= lay["client_width"], lay
    assert lay["cut"] == [], lay["cut"][:5]
    rec = page.locator(".pg-recommendation").first.bounding_box()
    polar = page.locator(".pg-polar").first.bounding_box()
    assert rec["x"] + rec["width"] <= w
    assert polar["width"] >= 400
    if w >= 1920:         # the extra width goes to the polar and the advice, not to margins
        assert polar["width"] >= 700, polar
        assert rec["width"] >= 600, rec
        assert rec["x"] + rec["width"] >= 0.95 * w, rec
    for css in ("pg-assess-now", "pg-print-view", "pg-palette"):   # buttons inside the page
        b = page.locator(f".{css}").first.bounding_box()
        assert b["x"] + b["width"] <= rec["x"] + 1, (css, b, rec)
    assert errors == [] and external == [], (errors, external)
