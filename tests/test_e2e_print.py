"""Print = screen, in Debian chromium on the shipped demo cube.

"Print this view" is downloaded from the page and read back with poppler's pdftotext: every
text the screen shows in the advice, the status and the method, and the label of every element
drawn on the screen's polar (own ship, each option point, each Circ.1228 band, the true courses
round the rim), is in the PDF; the printed wave headings use the screen's and the cube's
convention (180 = head seas).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import time
from pathlib import Path
from urllib.parse import urlparse

import pytest

CHROMIUM = Path("/usr/bin/chromium")
pytestmark = [pytest.mark.e2e, pytest.mark.equivalence,
              pytest.mark.filterwarnings("ignore::pytest.PytestRemovedIn10Warning")]

if not CHROMIUM.exists():
    pytest.skip(f"{CHROMIUM} not present: the browser tests need Debian's chromium",
                allow_module_level=True)
if shutil.which("pdftotext") is None:
    pytest.skip("pdftotext (poppler-utils) not present", allow_module_level=True)
pytest.importorskip("pytest_playwright", reason="pytest-playwright is not installed")
pn = pytest.importorskip("panel")

from polarguide.dashboard import serve  # noqa: E402

from cube_points import point_with_options  # noqa: E402

LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}
DOC = "Bokeh.documents[0]"
JS_META = f"{DOC}.get_model_by_name('polar-meta')"
JS_READY = (f"() => window.Bokeh && Bokeh.documents.length > 0 && {JS_META} && "
            f"{JS_META}.data.rev[0] > 0")
JS_DRAWN = f"""() => {{
  const g = n => {DOC}.get_model_by_name(n).data;
  const s = g('polar-screening');
  return {{own: Array.from(g('polar-own').text), options: Array.from(g('polar-options').text),
          bands: Array.from(s.text).filter((t, i) => s.alpha[i] > 0 && t),
          compass: Array.from(g('polar-compass').text).filter(t => t)}};
}}"""


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    return {**browser_type_launch_args, "executable_path": str(CHROMIUM),
            "args": ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"]}


@pytest.fixture(scope="module", autouse=True)
def _stop_servers():
    yield
    pn.state.kill_all_servers()


def _norm(t):
    return re.sub(r"\s+", " ", t.replace("\u00a0", " ")).strip()


def _rev(page):
    return int(page.locator(".pg-recommendation [data-rev]").first.get_attribute("data-rev"))


def test_printed_view_carries_everything_on_screen(browser, tmp_path):
    from polarguide.cube.io import resolve_cube_path
    from polarguide.cube.query import load_guide

    try:
        path = resolve_cube_path("demo")
    except Exception as exc:  # pragma: no cover - installation without the demo cube
        pytest.skip(f"the shipped demo cube is not available: {exc}")
    guide = load_guide(path)
    ini = point_with_options(guide)
    assert ini is not None
    url = serve(path, port=0, address="127.0.0.1", threaded=True).url
    page = browser.new_page(viewport={"width": 1280, "height": 800}, accept_downloads=True)
    errors, external = [], []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.on("request", lambda r: external.append(r.url) if (
        not r.url.startswith(("data:", "blob:"))
        and urlparse(r.url).hostname not in LOCAL_HOSTS) else None)
    try:
        page.goto(url)
        page.wait_for_function(JS_READY)
        for css, key in (("pg-gm-input", "gm_m"), ("pg-hs-input", "hs_m"),
                         ("pg-tp-input", "tp_s"), ("pg-course-input", "course_deg"),
                         ("pg-speed-input", "speed_kn")):
            before = _rev(page)
            box = page.locator(f".{css} input")
            box.fill(str(ini[key]))
            box.press("Enter")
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
