"""End-to-end: the served dashboard in Debian chromium through pytest-playwright.

The page must load with zero requests leaving 127.0.0.1, a new GM typed into ``.pg-gm-input``
must change the polar's data *in the browser* (the Bokeh document's ``polar-cells`` source), a
recommendation must appear in ``.pg-recommendation``; a screenshot is saved under tmp_path.
Skipped, with the reason, when /usr/bin/chromium or pytest-playwright is missing (never run
``playwright install``: CI installs chromium with apt).
"""

from __future__ import annotations

import os
import shutil
import time
import warnings

import pytest

from support.browser import DOC, E2E_MARKS, INPUT_FIELDS, JS_META, enter, require_browser, \
    running_dashboard, watch

pytestmark = [*E2E_MARKS]
require_browser()

from playwright.sync_api import expect  # noqa: E402

from synthetic_cube import write_synthetic_cube  # noqa: E402

JS_CELLS = f"{DOC}.get_model_by_name('polar-cells')"
JS_READY = (f"() => window.Bokeh && Bokeh.documents.length > 0 && {JS_CELLS} && "
            f"{JS_CELLS}.data.zone.length > 0")
JS_SIGNATURE = f"() => Array.from({JS_CELLS}.data.roll).join('|')"


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    """The synthetic cube (default layout) and the address of its dashboard."""
    cube = write_synthetic_cube(tmp_path_factory.mktemp("e2e") / "syn.nc")
    with running_dashboard(cube) as server:
        yield cube, server.url


@pytest.fixture(scope="module")
def served(synthetic):
    return synthetic[1]


@pytest.mark.regression
def test_page_loads_offline(page, served):
    w = watch(page)
    seen, external = w.seen, w.external
    page.goto(served)
    page.wait_for_function(JS_READY)
    expect(page.locator(".pg-polar")).to_be_visible()
    expect(page.locator(".pg-status")).to_contain_text("Inputs within the cube")
    expect(page.locator(".pg-recommendation")).to_contain_text("No change needed")
    page.wait_for_load_state("networkidle")
    assert len(seen) > 3
    assert external == [], f"requests leaving 127.0.0.1: {external}"


@pytest.mark.regression
def test_new_gm_redraws_polar_and_recommends(page, served, tmp_path):
    external = watch(page).external
    page.goto(served)
    page.wait_for_function(JS_READY)
    # following seas at low speed in a steep sea: the synthetic cube's parametric-roll zone
    enter(page, "pg-course-input", 180)
    enter(page, "pg-speed-input", 6)
    enter(page, "pg-hs-input", 7)
    expect(page.locator(".pg-polar")).to_be_visible()
    page.wait_for_function(f"() => {JS_CELLS}.data.roll.length > 0")
    before = page.evaluate(JS_SIGNATURE)
    enter(page, "pg-gm-input", 1.2)
    # redrawn in the browser: the Bokeh document's data changed
    page.wait_for_function(f"(b) => ({JS_SIGNATURE})() !== b", arg=before)
    expect(page.locator(".pg-recommendation")).to_contain_text("DANGER")
    expect(page.locator(".pg-recommendation")).to_contain_text("alter course")
    n_opts = page.evaluate("() => Bokeh.documents[0].get_model_by_name('polar-options')"
                           ".data.x.length")
    assert n_opts >= 2                                   # the options are drawn on the polar
    # outside the cube: a warning, and no cell left coloured as safe
    enter(page, "pg-gm-input", 3.2)
    expect(page.locator(".pg-status")).to_contain_text("outside the cube")
    page.wait_for_function(f"() => Array.from({JS_CELLS}.data.zone).every(z => z === 'no data')")
    enter(page, "pg-gm-input", 1.2)
    expect(page.locator(".pg-recommendation")).to_contain_text("alter course")
    shot = tmp_path / "dashboard.png"
    page.screenshot(path=str(shot), full_page=True)
    assert shot.stat().st_size > 10_000
    if os.environ.get("PG_KEEP_SCREENSHOT"):
        shutil.copy(shot, os.environ["PG_KEEP_SCREENSHOT"])
    assert external == [], f"requests leaving 127.0.0.1: {external}"


@pytest.mark.regression
def test_two_sessions_are_independent(browser, served):
    a, b = browser.new_page(), browser.new_page()
    try:
        a.goto(served)
        b.goto(served)
        a.wait_for_function(JS_READY)
        b.wait_for_function(JS_READY)
        sig_b = b.evaluate(JS_SIGNATURE)
        before = a.evaluate(JS_SIGNATURE)
        enter(a, "pg-gm-input", 2.2)
        a.wait_for_function(f"(s) => ({JS_SIGNATURE})() !== s", arg=before)
        assert b.evaluate(JS_SIGNATURE) == sig_b
    finally:
        a.close()
        b.close()


@pytest.mark.regression
def test_corrupt_cube_gives_a_clear_page(page, tmp_path):
    bad = tmp_path / "corrupt.nc"
    bad.write_bytes(b"\x89HDF\r\n not really a cube")
    with running_dashboard(bad) as server:
        page.goto(server.url)
        status = page.locator(".pg-status")
        expect(status).to_contain_text("ERROR")
        expect(status).to_contain_text("not a readable netCDF")
        expect(page.get_by_text("Traceback")).to_have_count(0)


# ----------------------------------------------------------------------------------------------
# the words never contradict the polar, on the shipped demo cube and a synthetic one
JS_STATE = f"""() => {{
  const doc = {DOC};
  const cells = doc.get_model_by_name('polar-cells').data;
  const own = doc.get_model_by_name('polar-own').data;
  const meta = doc.get_model_by_name('polar-meta').data;
  const rank = {{'safe': 0, 'caution': 1, 'no data': 2, 'danger': 3, 'capsize risk': 4}};
  let ownZone = 'no data';
  if (own.x.length > 0) {{
    const r = Math.hypot(own.x[0], own.y[0]);
    const th = Math.atan2(own.y[0], own.x[0]);
    const eps = 1e-6, tau = 2 * Math.PI;
    let best = -1;
    for (let i = 0; i < cells.zone.length; i++) {{
      if (r < cells.inner[i] - eps || r > cells.outer[i] + eps) continue;
      const span = ((cells.end[i] - cells.start[i]) % tau + tau) % tau;
      const off = ((th - cells.start[i]) % tau + tau) % tau;
      if (!(off <= span + eps || off >= tau - eps)) continue;
      if (rank[cells.zone[i]] > best) {{ best = rank[cells.zone[i]]; ownZone = cells.zone[i]; }}
    }}
  }}
  const zones = Array.from(cells.zone);
  return {{rev: meta.rev[0], in_range: meta.in_range[0], meta_zone: meta.own_zone[0],
           own_zone: ownZone, all_nodata: zones.every(z => z === 'no data'),
           any_safe: zones.some(z => z === 'safe'), all_safe: zones.every(z => z === 'safe')}};
}}"""


def _pane(page, css):
    """(data-rev, attributes, text) of a text pane (Panel renders it in a shadow root)."""
    el = page.locator(f".{css} [data-rev]").first
    return {"rev": int(el.get_attribute("data-rev")), "zone": el.get_attribute("data-zone"),
            "status": el.get_attribute("data-status"), "level": el.get_attribute("data-level"),
            "in_range": el.get_attribute("data-in-range"), "text": el.inner_text()}


def _rev(page):
    return _pane(page, "pg-recommendation")["rev"]


def _settled(page, after_rev, errors, timeout_s=20.0):
    """Wait until the polar and both panes show one revision newer than ``after_rev``."""
    t0 = time.monotonic()
    while True:
        assert errors == [], f"page errors: {errors}"
        st = page.evaluate(JS_STATE)
        rec, status = _pane(page, "pg-recommendation"), _pane(page, "pg-status")
        if st["rev"] > after_rev and st["rev"] == rec["rev"] == status["rev"]:
            time.sleep(0.3)                      # nothing newer still on its way
            st2 = page.evaluate(JS_STATE)
            if st2["rev"] == st["rev"] and _rev(page) == st["rev"]:
                return st, rec, status
        if time.monotonic() - t0 > timeout_s:
            raise AssertionError(f"polar rev {st['rev']}, recommendation rev {rec['rev']}, "
                                 f"status rev {status['rev']} (after {after_rev}): the page "
                                 f"never came to agree")
        time.sleep(0.1)


def _agree(page, errors, after_rev):
    """The advice and the status say what the polar shows; returns the settled state."""
    st, rec, status = _settled(page, after_rev, errors)
    assert st["own_zone"] == st["meta_zone"] == rec["zone"], (st, rec["zone"], rec["text"])
    if not st["in_range"]:
        assert st["all_nodata"], "outside the cube, yet a cell carries a zone"
        assert "NOT ASSESSED" in rec["text"] and "safe water" not in rec["text"]
        assert status["in_range"] == "0" and "outside the cube" in status["text"]
        assert "Inputs within the cube" not in status["text"]
    else:
        assert status["in_range"] == "1"
    if rec["zone"] == "safe":
        assert rec["status"] == "no_change" and "No change needed" in rec["text"]
    else:
        assert "No change needed" not in rec["text"] and "safe water (" not in rec["text"]
    if rec["status"] == "no_safe_option":
        assert not st["any_safe"] or rec["zone"] != "safe"
    return st, rec, status


def _step(page, errors, css, value):
    before = _rev(page)
    try:
        same = float(page.locator(f".{css} input").input_value()) == float(value)
    except ValueError:
        same = False
    enter(page, css, value)
    return _agree(page, errors, before - 1 if same else before)   # no change, no new revision


def _open(page, url):
    errors = watch(page).errors
    page.goto(url)
    page.wait_for_function(JS_READY)
    page.wait_for_function(f"() => {JS_META} && {JS_META}.data.rev[0] > 0")
    return errors


def _scenario(page, url, guide):
    """Every input kind against one cube; ``guide`` picks the cube's own values."""
    from polarguide.risk.zones import SAFE

    errors = _open(page, url)
    _agree(page, errors, 0)
    g0, g1 = float(guide.gm_m[0]), float(guide.gm_m[-1])
    h1 = float(guide.hs_m[-1])
    t0, t1 = float(guide.tp_s[0]), float(guide.tp_s[-1])
    gm_mid = float(guide.gm_m[(guide.gm_m.size - 1) // 2])
    st, rec, _ = _step(page, errors, "pg-gm-input", round(g0 - 0.1, 2))     # GM below
    assert not st["in_range"] and "GM" in _pane(page, "pg-status")["text"]
    st, rec, _ = _step(page, errors, "pg-hs-input", h1 + 1.0)               # still outside
    assert not st["in_range"]
    st, rec, _ = _step(page, errors, "pg-gm-input", gm_mid)                 # Hs above, GM in
    assert not st["in_range"] and "Hs" in _pane(page, "pg-status")["text"]
    st, rec, status = _step(page, errors, "pg-hs-input", float(guide.hs_m[0]) / 2)
    assert st["in_range"] and "below the cube's lowest height" in status["text"]   # assessed
    st, rec, _ = _step(page, errors, "pg-hs-input", float(guide.hs_m[0]))
    assert st["in_range"]
    st, rec, _ = _step(page, errors, "pg-gm-input", round(g1 + 0.3, 2))    # GM above
    assert not st["in_range"]
    _step(page, errors, "pg-gm-input", gm_mid)
    st, rec, _ = _step(page, errors, "pg-tp-input", t1 + 2.0)               # Tp above
    assert not st["in_range"] and "Tp" in _pane(page, "pg-status")["text"]
    st, rec, _ = _step(page, errors, "pg-tp-input", max(t0 - 2.0, 1.0))    # Tp below
    assert not st["in_range"]
    # an all-safe polar, found in the cube itself
    missing = []
    pick = next(((ld, gm, hs, tp) for ld in guide.loadings[:1] for gm in guide.gm_m
                 for hs in guide.hs_m for tp in guide.tp_s
                 if (guide.query(ld, gm, hs, tp, guide.thresholds(ld)).cell_zones()
                     == SAFE).all()), None)
    if pick is None:
        missing.append("no all-safe polar in this cube")
    else:
        _step(page, errors, "pg-gm-input", float(pick[1]))
        _step(page, errors, "pg-hs-input", float(pick[2]))
        st, rec, _ = _step(page, errors, "pg-tp-input", float(pick[3]))
        assert st["all_safe"] and rec["zone"] == "safe"
    # a loading change
    if len(guide.loadings) > 1:
        before = _rev(page)
        page.locator(".pg-loading-select select").select_option(guide.loadings[-1])
        _agree(page, errors, before)
    else:
        missing.append("one loading only: no loading change")
    # danger with no safe option: the lowest angles the cube can assess, at a point of the
    # cube where the guidance finds no safe change
    danger_pt = _no_safe_option_point(guide)
    if danger_pt is None:
        missing.append("no point with danger and no safe option in this cube")
    else:
        ld, gm, hs, tp, course, speed, caution, danger = danger_pt
        if ld != page.locator(".pg-loading-select select").input_value():
            before = _rev(page)
            page.locator(".pg-loading-select select").select_option(ld)
            _agree(page, errors, before)
        # caution first: a danger angle below the caution angle in use is refused
        for css, v in (("pg-gm-input", gm), ("pg-hs-input", hs), ("pg-tp-input", tp),
                       ("pg-course-input", course), ("pg-speed-input", speed),
                       ("pg-caution-input", caution)):
            _step(page, errors, css, v)
        st, rec, _ = _step(page, errors, "pg-danger-input", danger)
        assert rec["zone"] in ("danger", "capsize risk") and rec["status"] == "no_safe_option"
        _step(page, errors, "pg-danger-input", 25)
        _step(page, errors, "pg-caution-input", 15)
        _step(page, errors, "pg-gm-input", gm_mid)
    # rapid successive inputs: the page ends on the last one, and agrees with itself
    before = _rev(page)
    for v in (round(g0 - 0.2, 2), gm_mid, round(g1 + 0.5, 2), round(g0 - 0.3, 2)):
        box = page.locator(".pg-gm-input input")
        box.fill(str(v))
        box.press("Enter")
    st, rec, status = _agree(page, errors, before)
    t_end = time.monotonic() + 10
    while page.evaluate(JS_STATE)["in_range"] and time.monotonic() < t_end:
        time.sleep(0.1)
    st, rec, status = _agree(page, errors, before)
    assert not st["in_range"] and "NOT ASSESSED" in rec["text"]
    assert errors == [], f"page errors: {errors}"
    return missing


def _no_safe_option_point(guide):
    """(loading, GM, Hs, Tp, course, speed, caution, danger) where the own ship is in danger
    and no change reaches safe water, searched in the cube with its lowest assessable angles."""
    from polarguide.guidance import advice as advice_mod
    from polarguide.risk.zones import CAPSIZE, DANGER

    if guide.threshold_deg is not None:            # probability cube: its lowest thresholds
        angles = (float(guide.threshold_deg[0]), float(guide.threshold_deg[1]))
    else:                                          # below every tabulated maximum roll
        angles = (0.5, 0.9)
    lo, hi = guide.speed_limits()
    for ld in guide.loadings:
        thr = guide.thresholds(ld, *angles)
        for hs in guide.hs_m[::-1]:
            for gm in guide.gm_m:
                for tp in guide.tp_s:
                    s = guide.query(ld, gm, hs, tp, thr)
                    if (s.cell_zones() == 0).any():
                        continue
                    for course in (0.0, 180.0):
                        a = advice_mod.recommend(s, course, 0.5 * (lo + hi), 0.0,
                                               min_speed_kn=lo, max_speed_kn=hi)
                        if a.status == "no_safe_option" and a.zone in (DANGER, CAPSIZE):
                            return (ld, float(gm), float(hs), float(tp), course,
                                    0.5 * (lo + hi), *angles)
    return None


@pytest.mark.equivalence
def test_demo_cube_text_agrees_with_polar(page, demo_url, demo_guide):
    missing = _scenario(page, demo_url, demo_guide)
    if missing:   # the synthetic-cube test below exercises every case; say what this cube lacks
        warnings.warn("demo cube: " + "; ".join(missing))


@pytest.mark.equivalence
def test_synthetic_cube_text_agrees_with_polar(page, synthetic):
    from polarguide.cube import query as query_mod
    cube, url = synthetic
    assert _scenario(page, url, query_mod.load_guide(cube)) == []


@pytest.mark.equivalence
def test_probability_cube_text_agrees_with_polar(page, tmp_path):
    from polarguide.cube import query as query_mod
    cube = write_synthetic_cube(tmp_path / "syn_prob.nc", layout="probability",
                                hs=[1.0, 3.0, 5.0, 7.0], max_roll_by_loading={"light load": 20.0})
    with running_dashboard(cube) as server:
        missing = _scenario(page, server.url, query_mod.load_guide(cube))
    # beam seas stay below every tabulated angle in this cube: no polar without a safe cell
    assert missing in ([], ["no point with danger and no safe option in this cube"])


@pytest.mark.regression
@pytest.mark.slow
def test_demo_swell_and_live_assessment(page, demo_url, demo_guide):
    """Second wave system and 'assess this sea now' in the browser, the real simulation."""
    from cube_points import point_with_options

    ini = point_with_options(demo_guide)
    if ini is None:
        pytest.skip("the demo cube has no point in caution or danger with two safe changes")
    errors = _open(page, demo_url)
    for css, key in INPUT_FIELDS:
        _step(page, errors, css, ini[key])
    for css, v in (("pg-swell-hs-input", 2.5), ("pg-swell-tp-input", 16.0)):
        enter(page, css, v)
    st, rec, status = _step(page, errors, "pg-swell-dir-input", 20.0)
    assert "second wave system" in status["text"] and "first system alone" in status["text"]
    t0 = time.monotonic()
    page.locator(".pg-assess-now button").click()
    page.locator(".pg-live-result [data-live='done']").wait_for(timeout=150_000)
    took = time.monotonic() - t0
    live = page.locator(".pg-live-result [data-live='done']").inner_text()
    assert "LIVE ASSESSMENT (simulated now, not from the cube)" in live
    assert "own ship" in live and "option 1" in live
    assert took < 120.0, took
    before = _rev(page)
    enter(page, "pg-speed-input", 4.0)
    _agree(page, errors, before)
    expect(page.locator(".pg-live-result")).to_contain_text("OUT OF DATE")
    assert errors == []


@pytest.mark.regression
def test_period_kind_in_the_browser(page, served):
    errors = _open(page, served)
    _step(page, errors, "pg-tp-input", 9.0)
    before = _rev(page)
    page.locator(".pg-period-kind select").select_option(label=(
        "Tz: mean (zero-crossing) period, observed from the bridge"))
    st, rec, status = _agree(page, errors, before)
    assert "observed mean period Tz 9.0 s" in status["text"]
    expect(page.locator(".pg-polar")).to_be_visible()


@pytest.mark.regression
def test_office_tab_updates_without_page_errors(page, served):
    errors = _open(page, served)
    page.get_by_text("Loading office what-if").click()
    page.wait_for_function("() => Bokeh.documents[0].get_model_by_name('whatif-a-cells') && "
                           "Bokeh.documents[0].get_model_by_name('whatif-a-cells').data.zone"
                           ".length > 0")
    for v in (0.5, 1.2, 9.0, 2.0):
        enter(page, "pg-gm-a-input", v)
        want = "no data" if v in (0.5, 9.0) else None
        page.wait_for_function(
            "(w) => { const z = Array.from(Bokeh.documents[0].get_model_by_name("
            "'whatif-a-cells').data.zone); return w === null ? z.some(q => q !== 'no data') "
            ": z.every(q => q === w); }", arg=want)
        assert errors == [], errors
    expect(page.locator(".pg-whatif-a")).to_contain_text("GM 2.00 m")
