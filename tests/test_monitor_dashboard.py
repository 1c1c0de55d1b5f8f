"""The dashboard's live motion strip: hub and pane without a browser, and in Debian chromium
(`.pg-monitor` strip and `.pg-alarm` banner; any page error fails the test)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

pn = pytest.importorskip("panel")


def _log(path, alarm=True):
    """A CSV log: roll at half the pitch frequency, phase locked and growing (closed form)."""
    t = np.arange(0, 900, 0.25)
    rng = np.random.default_rng(0)
    if alarm:
        roll = 1.0 * np.exp(t / 400) * np.cos(2 * np.pi * t / 26.0)
    else:
        roll = 2.0 * np.cos(2 * np.pi * t / 13.0)
    roll = np.clip(roll, -30, 30) + 0.1 * rng.standard_normal(t.size)
    pitch = 1.5 * np.cos(2 * np.pi * t / 13.0 + 0.5) + 0.05 * rng.standard_normal(t.size)
    with open(path, "w") as f:
        f.write("t_s,roll_deg,pitch_deg\n")
        np.savetxt(f, np.column_stack([t, roll, pitch]), delimiter=",", fmt="%.4f")
    return path


def _hub(path, **kw):
    from polarguide.dashboard.monitor_pane import MonitorHub
    from polarguide.ship.model import load_ship

    hub = MonitorHub(str(path), ship=load_ship("demo"), **kw).start()
    return hub


@pytest.mark.regression
def test_pane_shows_alarm_and_acknowledges(tmp_path):
    from polarguide.dashboard.monitor_pane import MonitorPane, attach

    hub = _hub(_log(tmp_path / "a.csv"), replay="fast")
    t0 = time.monotonic()
    while not hub.finished and time.monotonic() - t0 < 60:
        time.sleep(0.1)
    assert hub.finished and hub.error is None
    pane = MonitorPane(hub)
    pane.refresh()
    assert pane.alarm.visible and "PARAMETRIC ROLL ALARM" in pane.alarm_text.object and " UTC (ship" in pane.alarm_text.object
    assert "roll period" in pane.readout.object
    pane._acknowledge()
    assert "acknowledged" in pane.alarm_text.object and pane.ack.disabled
    assert len(pane.src.data["t"]) > 100
    # the GM check follows the GM typed into the page's entry (found by its CSS hook)
    gm_in = pn.widgets.FloatInput(value=2.75, css_classes=["pg-gm-input"])
    page = attach(pn.Column(pn.Row(gm_in), "polar"), hub)
    strip = page.objects[0]
    readouts = [o for o in strip.select(pn.pane.HTML) if "roll period" in str(o.object)]
    assert readouts and "GM typed on this page 2.75 m" in readouts[0].object
    gm_in.value = 1.25
    pane2 = MonitorPane(hub, gm_widget=gm_in)
    assert "GM typed on this page 1.25 m" in pane2.readout.object
    plain = pn.Column("polar")
    assert attach(plain, None) is plain          # without --monitor the page is unchanged


@pytest.mark.regression
def test_no_alarm_for_synchronous_roll(tmp_path):
    from polarguide.dashboard.monitor_pane import MonitorPane

    hub = _hub(_log(tmp_path / "s.csv", alarm=False), replay="fast")
    t0 = time.monotonic()
    while not hub.finished and time.monotonic() - t0 < 60:
        time.sleep(0.1)
    pane = MonitorPane(hub)
    assert not pane.alarm.visible


@pytest.mark.regression
def test_bad_source_is_input_error():
    from polarguide.dashboard.monitor_pane import MonitorHub
    from polarguide.errors import InputError

    with pytest.raises(InputError):
        MonitorHub("tcp://x:1")
    with pytest.raises(InputError, match="not found"):
        MonitorHub("no-such-log.csv")


@pytest.mark.regression
@pytest.mark.parametrize("source,word", [("tcp://x:1", "SOURCE"), ("missing.csv", "not found")])
def test_serve_bad_monitor_source_exits_2(tmp_path, monkeypatch, capsys, source, word):
    from polarguide.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["serve", "--port", "0", "--monitor", source]) == 2   # before any serving
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err


CHROMIUM = Path("/usr/bin/chromium")


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    # the pytest-playwright session (shared with the other browser tests) in Debian chromium
    return {**browser_type_launch_args, "executable_path": str(CHROMIUM),
            "args": ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"]}


@pytest.mark.regression
@pytest.mark.e2e
@pytest.mark.skipif(not CHROMIUM.exists(), reason=f"{CHROMIUM} not present")
def test_strip_and_alarm_in_chromium(tmp_path, page):
    from polarguide.dashboard import serve

    import sys
    sys.path.insert(0, str(Path(__file__).parent))
    from synthetic_cube import write_synthetic_cube

    cube = write_synthetic_cube(tmp_path / "syn.nc")
    hub = _hub(_log(tmp_path / "a.csv"), replay="fast")
    t0 = time.monotonic()
    while not hub.finished and time.monotonic() - t0 < 60:
        time.sleep(0.1)
    server = serve(cube, port=0, address="127.0.0.1", threaded=True, monitor=hub)
    errors = []
    try:
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(server.url, wait_until="load", timeout=60000)
        page.wait_for_selector(".pg-monitor", timeout=60000)
        page.wait_for_selector(".pg-alarm", state="visible", timeout=30000)
        page.locator(".pg-alarm").get_by_text("PARAMETRIC ROLL ALARM").first.wait_for(
            timeout=20000)
        page.wait_for_selector(".pg-polar", timeout=30000)
        page.locator(".pg-alarm-ack button").first.click()
        page.locator(".pg-alarm").get_by_text("acknowledged").first.wait_for(
            timeout=20000)
        page.locator(".pg-monitor").get_by_text("roll period").first.wait_for(
            timeout=20000)
        page.screenshot(path=str(tmp_path / "monitor.png"))
    finally:
        pn.state.kill_all_servers()   # serve() returns only a listening, registered server
        server.join(timeout=30)
        hub.stop()
    assert not server.is_alive()
    assert not errors, errors
