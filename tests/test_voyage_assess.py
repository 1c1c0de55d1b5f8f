"""The assessment along the route, checked against the bridge page's own cube assessment; the
changes that clear a step; no forecast is never safe; the command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from polarguide import units

from polarguide.cube import query as query_mod
from polarguide.guidance import advice as advice_mod
from polarguide.errors import InputError
from polarguide.voyage import assess
from polarguide.voyage import forecast as fc
from polarguide.voyage import route as rt
from polarguide.voyage import synthetic as sy
from polarguide.cli import main as cli_main


def main(argv):
    """``polarguide voyage ARGV``."""
    return cli_main(["voyage", *argv])
from polarguide.risk.zones import CAUTION, DANGER, NO_DATA, SAFE

LOADING, GM = "light load", 1.5
RUN = rt.parse_time("2027-01-10T00:00Z")
SEA = {"swell1": (7.0, 270.0, 11.0)}      # Hs [m], from [deg], Tp [s]


def rtz_text(wps, speed=12.0, etd="2027-01-10T06:00:00Z", info='vesselGM="1.5"'):
    body = "\n".join(f'<waypoint id="{i + 1}" name="W{i + 1}"><position lat="{la}" lon="{lo}"/>'
                     f'<leg geometryType="Loxodrome"/></waypoint>' for i, (la, lo) in
                     enumerate(wps))
    sched = "\n".join(
        f'<scheduleElement waypointId="{i + 1}" ' + (f'etd="{etd}"' if i == 0 else
                                                     f'speed="{speed}"') + "/>"
        for i in range(len(wps)))
    return (f'<?xml version="1.0"?><route xmlns="http://www.cirm.org/RTZ/1/1" version="1.1">'
            f'<routeInfo routeName="T" {info}/><waypoints>{body}</waypoints>'
            f'<schedules><schedule id="1" name="s"><manual>{sched}</manual></schedule>'
            f'</schedules></route>')


# east, north-east, east: the middle leg has the swell on the quarter
WPS = [(46.0, -40.0), (46.0, -34.0), (49.0, -30.0), (49.0, -24.0)]


@pytest.fixture(scope="module")
def guide():
    return query_mod.load_guide("demo")


def uniform_forecast(tmp_path, systems=SEA, hours=None, lat=(40.0, 54.0), lon=(-50.0, -10.0),
                     name="f.nc"):
    hours = np.arange(0, 121, 6) if hours is None else hours
    la, lo = sy.grid_axes(lat, lon, 2.0)
    sea = sy.uniform_fields(RUN + 3600 * hours, la, lo, systems, run_time_s=RUN)
    return fc.read_forecast(sy.write_netcdf(sea, tmp_path / name))


def plan_of(tmp_path, wps=WPS, **kw):
    p = tmp_path / "r.rtz"
    p.write_text(rtz_text(wps, **kw))
    return rt.plan_voyage(rt.read_rtz(p))


def bridge(guide, thr, hs, tp, frm, course, speed):
    """The bridge page's own assessment at one time and place (dashboard/app.py's path)."""
    s = guide.query(LOADING, GM, hs, tp, thr)
    lo, hi = guide.speed_limits()
    return s, advice_mod.recommend(s, course, speed, frm, min_speed_kn=lo, max_speed_kn=hi)


# ----------------------------------------------------------------------------------------------
@pytest.mark.equivalence
def test_danger_on_one_leg_cleared_by_a_speed_change_on_that_leg(tmp_path, guide):
    f = uniform_forecast(tmp_path)
    plan = plan_of(tmp_path)
    thr = assess.voyage_thresholds(guide, LOADING)
    voy = assess.assess_voyage(plan, f, guide, LOADING, GM, thresholds=thr)
    hs, frm, tp = SEA["swell1"]
    on_leg = {0: [], 1: [], 2: []}
    for s in voy.steps:
        on_leg[s.leg].append(s)
        ps, adv = bridge(guide, thr, hs, tp, frm, s.course_deg, s.speed_kn)
        # the voyage's zone is the bridge page's zone at that time and place
        assert s.zone == adv.zone == int(ps.zone_at(s.speed_kn, units.wave_heading_from_true(
            s.course_deg, frm)))
        sea_changes = [(c.kind, round(c.course_deg, 6), round(c.speed_kn, 6))
                       for c in s.changes if c.kind != "later departure"]
        if s.zone in (CAUTION, DANGER):
            # ... and so are its changes, in the bridge page's order
            assert sea_changes == [(o.kind, round(o.course_deg, 6), round(o.speed_kn, 6))
                                   for o in adv.options]
        else:
            assert not sea_changes
    assert on_leg[1] and all(s.zone == DANGER for s in on_leg[1]), "scenario: danger on leg 2"
    assert all(s.zone == SAFE for s in on_leg[0] + on_leg[2]), "scenario: legs 1, 3 safe"
    # the speed change advised on leg 2, applied to leg 2 alone
    speed_opts = [c for c in on_leg[1][0].changes if c.kind in ("slower", "faster")]
    assert speed_opts, "a speed change clears the danger"
    v = speed_opts[0].speed_kn
    # the leg-wide check finds the same speed and says that it clears the whole leg
    lc = [c for c in voy.leg_changes if c.leg == 1]
    assert len(lc) == 1 and lc[0].clears and lc[0].speed_kn == pytest.approx(v)
    assert lc[0].before == len(on_leg[1]) and lc[0].worst_after == SAFE
    voy2 = assess.assess_voyage(rt.with_leg_speed(plan, 1, v), f, guide, LOADING, GM,
                                thresholds=thr)
    leg2 = [s for s in voy2.steps if s.leg == 1 and s.sailing]
    assert leg2 and all(s.speed_kn == pytest.approx(v) for s in leg2)
    assert all(s.zone == SAFE for s in voy2.steps)
    for s in leg2:   # cleared by the bridge page's own reading too
        ps, adv = bridge(guide, thr, hs, tp, frm, s.course_deg, v)
        assert adv.zone == SAFE


@pytest.mark.equivalence
def test_clear_options_is_recommend_for_one_system(guide):
    thr = guide.thresholds(LOADING)
    compared = 0
    for hs, tp, frm, course, speed in [(7.0, 11.0, 270.0, 42.0, 12.0), (6.0, 12.0, 300.0, 80.0, 8.0),
                                       (8.0, 10.5, 10.0, 200.0, 14.0), (6.0, 10.0, 0.0, 20.0, 6.0),
                                       (7.0, 11.0, 90.0, 150.0, 10.0)]:
        ps, adv = bridge(guide, thr, hs, tp, frm, course, speed)
        if adv.status != "change":
            continue
        compared += 1
        lo, hi = guide.speed_limits()
        got = assess.clear_options([(ps, frm)], course, speed, min_speed_kn=lo, max_speed_kn=hi)
        assert [(o.kind, o.course_deg, o.speed_kn, o.distance_kn) for o in got] == [
            (o.kind, o.course_deg, o.speed_kn, o.distance_kn) for o in adv.options]
    assert compared >= 2


@pytest.mark.regression
def test_two_systems_change_must_clear_both(guide):
    thr = guide.thresholds(LOADING)
    p1 = guide.query(LOADING, GM, 7.0, 11.0, thr)
    p2 = guide.query(LOADING, GM, 6.0, 11.0, thr)
    lo, hi = guide.speed_limits()
    both = assess.clear_options([(p1, 270.0), (p2, 200.0)], 42.0, 12.0, min_speed_kn=lo,
                                max_speed_kn=hi)
    assert both, "two systems: at least one change clears both in this sea"
    for o in both:
        for ps, frm in ((p1, 270.0), (p2, 200.0)):
            mu = units.wave_heading_from_true(o.course_deg, frm)
            assert ps.zone_at(o.speed_kn, mu) == SAFE


@pytest.mark.regression
def test_no_forecast_outside_area_and_time_is_never_safe(tmp_path, guide):
    # the forecast covers only west of 30 W and the first 60 h
    f = uniform_forecast(tmp_path, {"swell1": (2.5, 270.0, 11.0)}, hours=np.arange(0, 61, 6),
                         lon=(-50.0, -36.0))
    plan = plan_of(tmp_path, speed=5.0)
    voy = assess.assess_voyage(plan, f, guide, LOADING, GM)
    out_area = [s for s in voy.steps if s.lon_deg > -36.0 and s.time_s <= RUN + 60 * 3600]
    out_time = [s for s in voy.steps if s.time_s > RUN + 60 * 3600]
    inside = [s for s in voy.steps if s.lon_deg < -36.5 and s.time_s < RUN + 59 * 3600]
    assert out_area and out_time and inside
    for s in out_area + out_time:
        assert s.zone == NO_DATA and not s.forecast and "NO FORECAST" in s.text
    assert all(s.zone == SAFE and s.forecast for s in inside)
    assert voy.worst() != SAFE


@pytest.mark.regression
def test_sea_outside_the_cube_is_not_assessed(tmp_path, guide):
    f = uniform_forecast(tmp_path, {"swell1": (4.0, 270.0, 19.0)})
    voy = assess.assess_voyage(plan_of(tmp_path), f, guide, LOADING, GM)
    assert all(s.zone == NO_DATA and s.forecast for s in voy.steps)
    assert "Tp 19" in voy.steps[0].text


@pytest.mark.regression
def test_later_departure_when_the_storm_has_passed(tmp_path, guide):
    hours = np.arange(0, 121, 6)
    la, lo = sy.grid_axes((40.0, 54.0), (-50.0, -10.0), 2.0)
    sea = sy.uniform_fields(RUN + 3600 * hours, la, lo, SEA, run_time_s=RUN)
    sea.systems["swell1"]["hs"][hours >= 48] = 2.0       # the swell goes down after 48 h
    f = fc.read_forecast(sy.write_netcdf(sea, tmp_path / "storm.nc"))
    plan = plan_of(tmp_path)
    voy = assess.assess_voyage(plan, f, guide, LOADING, GM, max_delay_h=72)
    bad = [s for s in voy.steps if s.zone == DANGER]
    assert bad
    for s in bad:
        later = [c for c in s.changes if c.kind == "later departure"]
        assert later and s.changes[-1] is later[0]            # listed after the sea changes
        d = later[0].delay_h
        # the smallest multiple of the step at which the sea at that point is safe
        assert (s.time_s + 3600 * d - RUN) / 3600 > 42.0
        assert (s.time_s + 3600 * (d - 3) - RUN) / 3600 < 48.0


@pytest.mark.regression
def test_uncertain_period_read_at_every_meaning(tmp_path, guide):
    # a mean period of unknown moment: Tm01 reading and its other meanings all assessed
    la, lo = sy.grid_axes((40.0, 54.0), (-50.0, -10.0), 2.0)
    hours = np.arange(0, 121, 6)
    sea = sy.uniform_fields(RUN + 3600 * hours, la, lo, {"swell1": (7.0, 270.0, 11.0)})
    p = sy.write_grib(sea, tmp_path / "f.grib2", "ecmwf", 2, fields=["swh1", "mwd1", "mwp1"])
    f = fc.read_forecast(p)
    voy = assess.assess_voyage(plan_of(tmp_path), f, guide, LOADING, GM, advise=False)
    x = voy.steps[0].seas[0]
    assert x.period_kind == "tm01" and len(x.tp_alt_s) == 2
    spectrum, gamma = assess._cube_spectrum(guide)
    assert x.tp_s == pytest.approx(fc.tp_from_period(x.period_s, "tm01", spectrum, gamma)[0])
    assert x.tp_s == pytest.approx(11.0, abs=0.01)   # written as Tm01 of an 11 s peak
    assert sorted(x.tp_alt_s) == pytest.approx(sorted(
        [fc.tp_from_period(x.period_s, k, spectrum, gamma)[0] for k in ("tm02", "peak")]))
    thr = guide.thresholds(LOADING)
    for s in voy.steps:
        mu = units.wave_heading_from_true(s.course_deg, 270.0)
        zones = [int(guide.query(LOADING, GM, 7.0, t, thr).zone_at(s.speed_kn, mu))
                 for t in (s.seas[0].tp_s,) + s.seas[0].tp_alt_s]
        real = [z for z in zones if z != NO_DATA]
        expect = int(query_mod.worst_zone(*real)) if zones[0] != NO_DATA else NO_DATA
        assert s.zone == expect


@pytest.mark.regression
def test_roll_limit_from_the_route(guide):
    t = assess.voyage_thresholds(guide, LOADING, 22.0)
    assert t.danger_deg == 22.0
    assert assess.voyage_thresholds(guide, LOADING, float("nan")).danger_deg == \
        guide.thresholds(LOADING).danger_deg
    with pytest.raises(InputError, match="vesselMaxRoll"):
        assess.voyage_thresholds(guide, LOADING, 10.0)


@pytest.mark.regression
def test_live_two_system_assessment_within_its_budget(tmp_path, guide):
    f = uniform_forecast(tmp_path, {"wind_sea": (3.0, 200.0, 9.0), "swell1": (4.0, 270.0, 12.0)})
    plan = plan_of(tmp_path)
    calls = []

    def fake(ship, loading, gm_m, systems, speed, *, thresholds_deg, **kw):
        calls.append((len(systems), speed))
        return {"p_exceed": [{"threshold_deg": a, "p_upper": 0.5} for a in thresholds_deg],
                "p_capsize": 0.0, "most_probable_max_deg": 30.0, "realizations": []}

    voy = assess.assess_voyage(plan, f, guide, LOADING, GM, live=True, live_points=4,
                               simulate=fake, ship="demo")
    live = [s for s in voy.steps if s.zone_source == "live"]
    assert len(live) == 4 and len(calls) == 4 and all(n == 2 for n, _ in calls)
    assert all(s.zone == DANGER and "live two-system" in s.live_text for s in live)
    assert voy.live_points == 4


# ----------------------------------------------------------------------------------------------
@pytest.mark.regression
def test_cli_demo_outputs(tmp_path, capsys):
    out_nc, out_csv, pdf = tmp_path / "v.nc", tmp_path / "v.csv", tmp_path / "v.pdf"
    assert main(["demo", "--json", "--no-progress", "--out", str(out_nc), "--pdf",
                 str(pdf)]) == 0
    d = json.loads(capsys.readouterr().out)
    prov = d["provenance"]
    assert prov["forecast_centre"] and prov["forecast_run"].startswith("2027-01-10")
    assert prov["cube"].endswith("demo.nc") and prov["loading"] == "light load"
    assert prov["gm_m"] == 1.5 and prov["route_format"] == "RTZ 1.1"
    steps = d["steps"]
    assert len(steps) == d["summary"]["steps"] > 70
    assert {s["zone"] for s in steps} >= {"safe", "danger", "no data"}
    assert any(s["advice"] for s in steps if s["zone"] == "danger")
    # the demo voyage as shipped: danger only on leg 3, in the swell on the quarter, cleared
    # there by more speed or a course offset; no forecast only after the forecast's end
    assert {s["leg"] for s in steps if s["zone"] == "danger"} == {3}
    kinds = {c["kind"] for s in steps if s["zone"] == "danger" for c in s["changes"]}
    assert {"faster", "starboard"} <= kinds
    end = rt.parse_time("2027-01-19T00:00Z")
    assert all((s["zone"] == "no data") == (s["time_s"] > end) for s in steps)
    assert pdf.read_bytes()[:4] == b"%PDF"
    import xarray as xr
    with xr.open_dataset(out_nc) as ds:
        assert ds.sizes["time"] == len(steps) and "forecast" in ds.attrs
        assert "swell1_hs_m" in ds and ds.attrs["cube"].endswith("demo.nc")
    assert main(["demo", "--no-progress", "--out", str(out_csv), "--step-h", "24",
                 "--max-delay-h", "0"]) == 0
    text = capsys.readouterr().out
    assert "Forecast:" in text and "danger" in text
    rows = [ln for ln in out_csv.read_text().splitlines() if not ln.startswith("#")]
    assert rows[0].startswith("time,") and len(rows) - 1 < len(steps)


@pytest.mark.regression
@pytest.mark.parametrize("args, words", [
    (["{bad}", "--forecast", "{nc}", "--loading", "light load"], ["bad.rtz", "waypoint", "95"]),
    (["{good}", "--forecast", "{junk}", "--loading", "light load"], ["junk.nc"]),
    (["{good}", "--forecast", "{nc}", "--loading", "deck cargo"], ["--loading", "deck cargo"]),
    (["{nogm}", "--forecast", "{nc}", "--loading", "light load"], ["--gm"]),
    (["{good}", "--forecast", "{nc}", "--loading", "light load", "--out", "x.txt"], ["--out"]),
])
def test_cli_errors_one_message_exit_2(tmp_path, capsys, args, words):
    good = tmp_path / "good.rtz"
    good.write_text(rtz_text(WPS))
    (tmp_path / "bad.rtz").write_text(rtz_text(WPS).replace('lat="49.0"', 'lat="95"', 1))
    (tmp_path / "nogm.rtz").write_text(rtz_text(WPS, info=""))
    (tmp_path / "junk.nc").write_text("junk")
    nc = tmp_path / "f.nc"
    la, lo = sy.grid_axes((40.0, 54.0), (-50.0, -10.0), 2.0)
    sy.write_netcdf(sy.uniform_fields(RUN + 3600 * np.arange(0, 121, 6), la, lo, SEA), nc)
    names = {"bad": tmp_path / "bad.rtz", "good": good, "nogm": tmp_path / "nogm.rtz",
             "nc": nc, "junk": tmp_path / "junk.nc"}
    argv = [a.format(**names) for a in args] + ["--no-progress"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err
