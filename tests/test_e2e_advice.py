"""Advice the ship can hold, in Debian chromium on the shipped demo cube.

Every recommended point drawn on the polar, and its neighbourhood (the stated course tolerance
either side, the stated speed tolerance either side), lies in safe cells of the polar the
browser holds; course changes smaller than twice the tolerance are not offered; the headline
quotes the chance of the zone's own angle with its bound; GM what-ifs give loadable intervals
only; outside the cube the polar stays "not assessed" while the Circ.1228 screening stays on and
the nearest assessed point is given, labelled as such.
"""

from __future__ import annotations

import math
import re
import time

import pytest

from support.browser import DOC, E2E_MARKS, INPUT_FIELDS, JS_META, enter, require_browser

pytestmark = [*E2E_MARKS, pytest.mark.regression]
require_browser()

from playwright.sync_api import expect  # noqa: E402

from cube_points import point_with_options  # noqa: E402

JS_POLAR = f"""() => {{
  const c = {DOC}.get_model_by_name('polar-cells').data;
  const o = {DOC}.get_model_by_name('polar-options').data;
  const w = {DOC}.get_model_by_name('polar-own').data;
  const s = {DOC}.get_model_by_name('polar-screening').data;
  return {{inner: Array.from(c.inner), outer: Array.from(c.outer), start: Array.from(c.start),
          end: Array.from(c.end), zone: Array.from(c.zone), ox: Array.from(o.x),
          oy: Array.from(o.y), own_x: Array.from(w.x), own_y: Array.from(w.y),
          screen_alpha: Array.from(s.alpha), rev: {JS_META}.data.rev[0]}};
}}"""
RANK = {"safe": 0, "caution": 1, "no data": 2, "danger": 3, "capsize risk": 4}


def _rev(page):
    return int(page.locator(".pg-recommendation [data-rev]").first.get_attribute("data-rev"))


def _enter(page, css, value):
    before = _rev(page)
    if page.locator(f".{css} input").input_value() == str(value):
        return
    enter(page, css, value)
    t0 = time.monotonic()
    while _rev(page) <= before:
        assert time.monotonic() - t0 < 15, f"no update after {css} = {value}"
        time.sleep(0.05)
    time.sleep(0.2)


def _zone_at(p, x, y):
    """The worst zone of the cells holding the point (x, y) of the polar (as the page does)."""
    r, th = math.hypot(x, y), math.atan2(y, x)
    tau, eps, best, zone = 2 * math.pi, 1e-6, -1, "no data"
    for i, z in enumerate(p["zone"]):
        if r < p["inner"][i] - eps or r > p["outer"][i] + eps:
            continue
        span = ((p["end"][i] - p["start"][i]) % tau + tau) % tau
        off = ((th - p["start"][i]) % tau + tau) % tau
        if off <= span + eps or off >= tau - eps:
            if RANK[z] > best:
                best, zone = RANK[z], z
    return zone


def test_recommended_points_and_their_neighbourhood_are_safe(demo_page, demo_guide):
    page, errors, external = demo_page
    guide = demo_guide
    ini = point_with_options(guide)
    assert ini is not None, "the demo cube has no point in caution or danger with two options"
    for css, key in INPUT_FIELDS:
        _enter(page, css, ini[key])
    rec = page.locator(".pg-recommendation [data-rev]").first
    text = rec.inner_text()
    zone = rec.get_attribute("data-zone")
    assert zone in ("caution", "danger"), text
    m = re.search(r"within ±([\d.]+)° of course and ±([\d.]+) kn of speed", text)
    assert m, f"the tolerance is not stated: {text}"
    dc, dv = float(m.group(1)), float(m.group(2))
    assert dc >= 5.0 and dv >= 1.0
    # the headline quotes the chance of the zone's own angle, with its bound
    t = guide.thresholds(ini["loading"])
    angle = t.danger_deg if zone == "danger" else t.caution_deg
    head = text.split("\n")[0]
    assert f"chance of roll > {angle:g}°" in head and "upper bound" in head, head
    assert f"{100 * t.p_limit:g} % limit" in head, head
    for n in re.findall(r"alter course (\d+)°", text):
        assert int(n) >= 2 * dc, f"a course change smaller than {2 * dc:g}° offered: {text}"
    p = page.evaluate(JS_POLAR)
    assert len(p["ox"]) >= 2
    lo, hi = guide.speed_limits()
    for x, y in zip(p["ox"], p["oy"]):
        r, th = math.hypot(x, y), math.atan2(y, x)
        for dth in (-dc, 0.0, dc):
            for dr in (-dv, 0.0, dv):
                rr = min(max(r + dr, min(lo, r)), max(hi, r))
                a = th + math.radians(dth)
                z = _zone_at(p, rr * math.cos(a), rr * math.sin(a))
                assert z == "safe", (f"option at {r:.1f} kn, {math.degrees(th):.0f}° screen: "
                                     f"{z} at {rr:.1f} kn, {dth:+g}°")
    assert errors == [] and external == [], (errors, external)


def test_gm_what_if_offers_loadable_intervals_only(demo_page):
    page, errors, external = demo_page
    page.get_by_text("Loading office what-if").click()
    page.wait_for_function(f"() => {DOC}.get_model_by_name('whatif-a-cells') && "
                           f"{DOC}.get_model_by_name('whatif-a-cells').data.zone.length > 0")
    seen = []
    for gm in ("1.5", "1.75", "2"):
        box = page.locator(".pg-gm-a-input input")
        box.fill(gm)
        box.press("Enter")
        expect(page.locator(".pg-whatif-a")).to_contain_text(f"GM {float(gm):.2f} m")
        txt = page.locator(".pg-min-gm [data-min-gm]").first.inner_text()
        seen.append(txt)
        single = re.findall(r"(\d+\.\d\d)-(\d+\.\d\d) m", txt)
        assert all(float(b) - float(a) >= 0.05 - 1e-9 for a, b in single), txt
        w = page.locator(".pg-whatif-a [data-whatif]").first.inner_text()
        if "max roll" in w:           # a max-roll figure beside a zone label is explained
            assert "not the zone rule" in w, w
    assert any(("Smallest GM" in s) or ("No loadable GM" in s) for s in seen), seen
    page.get_by_text("Bridge", exact=True).click()
    assert errors == [] and external == [], (errors, external)


@pytest.mark.parametrize("css, value", [("pg-gm-input", 0.9), ("pg-gm-input", 0.5),
                                        ("pg-gm-input", 3.5), ("pg-hs-input", 14),
                                        ("pg-tp-input", 6), ("pg-tp-input", 20)])
def test_outside_the_cube_screening_stays_on(demo_page, css, value):
    page, errors, external = demo_page
    for c, v in (("pg-gm-input", 1.5), ("pg-hs-input", 6), ("pg-tp-input", 12),
                 ("pg-course-input", 0), ("pg-speed-input", 12)):
        if c != css:
            _enter(page, c, v)
    _enter(page, css, value)
    p = page.evaluate(JS_POLAR)
    assert set(p["zone"]) == {"no data"}, "outside the cube a cell carries a zone"
    rec = page.locator(".pg-recommendation [data-rev]").first.inner_text()
    assert "NOT ASSESSED" in rec and "safe water" not in rec and "No change needed" not in rec
    assert "Circ.1228 screening (needs only TR and TE): own ship" in rec, rec
    assert "Nearest assessed point, for orientation only" in rec, rec
    method = page.locator(".pg-method").first.inner_text()
    assert "TR = not available" not in method, method
    assert errors == [] and external == [], (errors, external)
