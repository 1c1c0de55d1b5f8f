"""The motion monitor on the bridge page, with the shipped demo log (data/monitor/) and cube.

No figure before the record supports it (the readout says what is missing and how long to
wait); the GM implied by the roll period appears on the demo log; under an active alarm the
banner is large, high-contrast, with UTC and ship's time, the advice says so first, and the
advice says where the polar's inputs come from. In Debian chromium; any page error or request
beyond the page's own server fails.
"""

from __future__ import annotations

import re
import time
from contextlib import ExitStack
from pathlib import Path

import pytest

from support.browser import CHROMIUM, new_page, running_dashboard, set_palette

REPO = Path(__file__).resolve().parents[1]
DEMO_LOG = REPO / "data" / "monitor" / "demo_parametric_roll.csv"
pytestmark = [pytest.mark.regression,
              pytest.mark.filterwarnings("ignore::pytest.PytestRemovedIn10Warning")]
pn = pytest.importorskip("panel")


def _hub(path):
    from polarguide.dashboard.monitor_pane import MonitorHub
    from polarguide.ship.model import load_ship

    hub = MonitorHub(str(path), ship=load_ship("demo"), loading="full load",
                     replay="fast").start()
    t0 = time.monotonic()
    while not hub.finished and time.monotonic() - t0 < 120:
        time.sleep(0.1)
    assert hub.finished and hub.error is None, hub.error
    return hub


def test_no_period_before_the_record_supports_it(tmp_path):
    from polarguide.dashboard.monitor_pane import MonitorPane

    if not DEMO_LOG.exists():
        pytest.skip(f"{DEMO_LOG} not present")
    lines = DEMO_LOG.read_text().splitlines()
    head = [x for x in lines if x.startswith("#")]
    body = [x for x in lines if not x.startswith("#")]
    short = tmp_path / "first_minute.csv"
    rows = [body[0]] + [x for x in body[1:] if float(x.split(",")[0]) <= 60.0]
    short.write_text("\n".join(head + rows) + "\n")
    pane = MonitorPane(_hub(short))
    text = pane.readout.object
    assert "roll period: not yet" in text, text
    m = re.search(r"wait about (\d+) s more", text)
    assert m and int(m.group(1)) > 0, text
    assert not re.search(r"roll period \d", text), text              # no figure yet
    assert "GM implied" not in text
    full = MonitorPane(_hub(DEMO_LOG)).readout.object               # the whole demo log
    assert re.search(r"roll period \d+\.\d &plusmn;", full), full
    assert re.search(r"GM implied by the period \d\.\d\d", full), full


@pytest.mark.e2e
@pytest.mark.skipif(not CHROMIUM.exists(), reason=f"{CHROMIUM} not present")
def test_alarm_first_with_clock_times_on_the_demo_log(browser, demo_cube):
    from polarguide.dashboard import audit

    if not DEMO_LOG.exists():
        pytest.skip(f"{DEMO_LOG} not present")
    hub = _hub(DEMO_LOG)
    assert hub.monitor.snapshot()["status"].get("alarm"), "the demo log ends without alarm"
    with ExitStack() as stack:                  # closed in reverse: page, server, hub
        stack.callback(hub.stop)
        server = stack.enter_context(running_dashboard(demo_cube, monitor=hub))
        page, errors, external = new_page(browser)
        stack.callback(page.close)
        page.goto(server.url)
        banner = page.locator(".pg-alarm [data-alarm='active']").first
        banner.wait_for(timeout=60_000)
        text = banner.inner_text()
        assert re.search(r"since \d\d:\d\d:\d\d UTC \(ship's time \d\d:\d\d:\d\d, UTC", text), text
        size = banner.evaluate("e => parseFloat(getComputedStyle(e).fontSize)")
        assert size >= 20, size
        rec = page.locator(".pg-recommendation [data-rev]").first
        t0 = time.monotonic()
        while "PARAMETRIC ROLL ALARM" not in rec.inner_text():
            assert time.monotonic() - t0 < 20, rec.inner_text()
            time.sleep(0.2)
        advice = rec.inner_text()
        assert advice.strip().startswith("PARAMETRIC ROLL ALARM"), advice   # said first
        assert "Polar inputs: GM, sea, course and speed as typed on this page" in advice
        readout = page.locator(".pg-monitor [data-monitor]").first.inner_text()
        assert re.search(r"GM implied by the period \d\.\d\d", readout), readout
        for pal in ("day", "night"):
            set_palette(page, pal)
            items = page.evaluate(audit.JS_CONTRAST)
            bad = [d for d in items if d["ratio"] < audit.MIN_CONTRAST]
            assert not bad, (pal, audit.worst(bad))
            assert any("PARAMETRIC ROLL ALARM" in d["text"] for d in items)
        assert errors == [] and external == [], (errors, external)
