"""The dashboard's Voyage tab without a server: data sources, the chosen step, the link to the
bridge polar, errors on the page."""

from __future__ import annotations

import numpy as np
import pytest

pn = pytest.importorskip("panel")

from bokeh.document import Document

from polarguide.cube import query
from polarguide.dashboard.voyage_tab import VoyageTab, apply_to_bridge, voyage_tab
from polarguide.voyage import assess
from polarguide.voyage import forecast as fc
from polarguide.voyage import route as rt
from polarguide.voyage import synthetic as sy
from polarguide.risk.zones import NO_DATA, PALETTES, SAFE

RUN = rt.parse_time("2027-01-10T00:00Z")


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    d = tmp_path_factory.mktemp("voy")
    g = query.load_guide("demo")
    la, lo = sy.grid_axes((40.0, 54.0), (-50.0, -28.0), 2.0)
    sea = sy.uniform_fields(RUN + 3600 * np.arange(0, 73, 6), la, lo,
                            {"wind_sea": (3.0, 200.0, 9.0), "swell1": (7.0, 270.0, 11.0)})
    f = fc.read_forecast(sy.write_netcdf(sea, d / "f.nc"))
    r = rt.read_csv_route(_csv(d))
    plan = rt.plan_voyage(r, speed_kn=12.0)
    voy = assess.assess_voyage(plan, f, g, "light load", 1.5)
    return g, voy, d


def _csv(d):
    p = d / "r.csv"
    p.write_text("name,lat,lon,etd\nA,46,-40,2027-01-10T06:00Z\nB,46,-34,\nC,49,-30,\n"
                 "D,49,-20,\n")
    return p


@pytest.mark.regression
def test_sources_follow_the_voyage(setup):
    g, voy, _ = setup
    got = []
    tab = VoyageTab(g, voy, on_select=got.append)
    pts = tab.points.data
    assert len(pts["lon"]) == len(voy.steps)
    pal = PALETTES["day"].zone
    assert pts["color"] == [pal[s.zone] for s in voy.steps]
    assert pts["zone"] == [s.zone for s in voy.steps]
    # past 28 W there is no forecast: grey, "?", never the safe colour
    far = [i for i, s in enumerate(voy.steps) if s.lon_deg > -28.0]
    assert far and all(pts["zone"][i] == NO_DATA and pts["label"][i] == "?" for i in far)
    assert set(tab.seas) == {"wind_sea", "swell1"}
    # the first step that is not safe is chosen at start, and reported to the callback
    first = next(i for i, s in enumerate(voy.steps) if s.zone != SAFE)
    assert got and got[-1]["index"] == first
    Document().add_root(tab.view.get_root(Document()))


@pytest.mark.regression
def test_choosing_a_step_links_to_the_bridge_polar(setup):
    g, voy, _ = setup
    from polarguide.dashboard.app import BridgeDashboard

    got = []
    tab = VoyageTab(g, voy, on_select=got.append)
    i = next(k for k, s in enumerate(voy.steps) if s.forecast and s.leg == 1)
    tab.points.selected.indices = [i]            # a click on the strip or the map
    assert tab.step.value == i and got[-1]["index"] == i
    info = got[-1]
    assert info["hs_m"] == pytest.approx(7.0) and info["swell"][0] == pytest.approx(3.0)
    dash = BridgeDashboard(g)
    assert apply_to_bridge(dash, info)
    s = voy.steps[i]
    # the bridge polar then shows the voyage's zone for that time and place
    assert dash.advice.zone == s.zone_cube
    assert "pg-voyage-selected" in tab.selected_text.css_classes
    nof = next(k for k, x in enumerate(voy.steps) if not x.forecast)
    tab.step.value = nof
    assert not apply_to_bridge(dash, got[-1])


@pytest.mark.regression
def test_errors_go_to_the_page(setup):
    g, voy, d = setup
    name, view = voyage_tab(g, voy)
    tab = view.voyage_tab
    assert name == "Voyage"
    tab.route_input.value = str(d / "missing.rtz")
    assert tab.run() is None
    assert "ERROR" in tab.status.object and "missing.rtz" in tab.status.object
    tab.route_input.value = str(_csv(d))
    tab.forecast_input.value = str(d / "f.nc")
    tab.gm.value = 1.5
    assert tab.run() is None            # the CSV has a departure but no speeds
    assert "speed" in tab.status.object


@pytest.mark.regression
def test_the_bridge_page_has_a_voyage_tab_that_links_to_its_polar():
    """The dashboard's third tab is the voyage screening, built when first opened; choosing a
    step there sets the bridge tab's inputs to that time and place and shows the bridge tab."""
    from polarguide.dashboard.app import BridgeDashboard

    dash = BridgeDashboard(query.load_guide("demo"))
    assert [t for t in dash.tabs._names] == ["Bridge", "Loading office what-if", "Voyage"]
    assert dash.voyage_tab is None                      # not built until opened
    dash.tabs.active = 2
    tab = dash.voyage_tab
    assert tab is not None and dash.voyage.objects[0] is tab.view
    i = next(k for k, s in enumerate(tab.voyage.steps) if s.forecast and s.zone_cube != SAFE)
    tab.step.value = i
    s = tab.voyage.steps[i]
    assert dash.tabs.active == 0                        # back on the bridge, at that step
    assert dash.advice.zone == s.zone_cube
    from polarguide.dashboard.voyage_tab import step_info

    info = step_info(tab.voyage, i)
    assert dash.hs.value == pytest.approx(round(info["hs_m"], 2))
    assert dash.course.value == pytest.approx(round(info["course_deg"], 1))
