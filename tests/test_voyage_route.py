"""Route files (RTZ 1.0-1.2, CSV), leg geometry and the ship's position in time."""

from __future__ import annotations

import math

import numpy as np
import pytest

from polarguide.voyage import route as rt

R = rt.EARTH_RADIUS_M


def rtz(version="1.2", waypoints=None, schedule="", info='vesselGM="1.8" vesselMaxRoll="22"',
        default_leg=""):
    ns = f"http://www.cirm.org/RTZ/{version.replace('.', '/')}"
    wps = waypoints or [
        ("1", "Start", 50.0, -10.0, ""),
        ("2", "Mid", 50.0, -20.0, '<leg geometryType="Orthodrome"/>'),
        ("3", "End", 45.0, -30.0, '<leg geometryType="Loxodrome" speedMin="8" speedMax="20"/>'),
    ]
    body = "\n".join(f'<waypoint id="{i}" name="{n}"><position lat="{la}" lon="{lo}"/>{leg}'
                     f'</waypoint>' for i, n, la, lo, leg in wps)
    dwp = f"<defaultWaypoint>{default_leg}</defaultWaypoint>" if default_leg else ""
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<route xmlns="{ns}" version="{version}">\n'
            f'<routeInfo routeName="Test" {info}/>\n<waypoints>{dwp}\n{body}\n</waypoints>\n'
            f'{schedule}</route>\n')


MANUAL = """<schedules><schedule id="1" name="plan"><manual>
<scheduleElement waypointId="1" etd="2027-01-10T06:00:00Z"/>
<scheduleElement waypointId="2" speed="15"/>
<scheduleElement waypointId="3" speed="12"/>
</manual></schedule></schedules>"""

CALCULATED = """<schedules><schedule id="7" name="calc"><calculated>
<scheduleElement waypointId="1" etd="2027-01-10T06:00:00Z"/>
<scheduleElement waypointId="2" eta="2027-01-11T00:00:00Z" etd="2027-01-11T02:00:00Z"/>
<scheduleElement waypointId="3" eta="2027-01-12T08:30:00+01:00"/>
</calculated></schedule></schedules>"""


def write(tmp_path, text, name="r.rtz"):
    p = tmp_path / name
    p.write_text(text)
    return p


# ----------------------------------------------------------------------------------------------
# geodesy against closed forms
@pytest.mark.independent
def test_distances_and_courses_closed_forms():
    # along the equator and a meridian: R times the angle
    assert rt.gc_distance_m(0, 0, 0, 30) == pytest.approx(R * math.radians(30), rel=1e-12)
    assert rt.gc_distance_m(10, 5, 40, 5) == pytest.approx(R * math.radians(30), rel=1e-12)
    # a rhumb line along a parallel: R cos(lat) dlon; the great circle is shorter
    d_rh = rt.rhumb_distance_m(60, 0, 60, 40)
    assert d_rh == pytest.approx(R * math.cos(math.radians(60)) * math.radians(40), rel=1e-12)
    assert rt.gc_distance_m(60, 0, 60, 40) < d_rh
    assert rt.rhumb_course_deg(60, 0, 60, 40) == pytest.approx(90.0)
    # great circle leaving a parallel heads poleward of east; a quarter of the equator
    assert rt.gc_course_deg(60, 0, 60, 40) < 90.0
    assert rt.gc_course_deg(0, 0, 0, 90) == pytest.approx(90.0)
    assert rt.gc_course_deg(0, 0, 50, 0) == pytest.approx(0.0)
    # spherical law of cosines for the distance between two arbitrary points
    a, b, c, d = 40.45, -73.8, 49.87, -6.45
    p1, l1, p2, l2 = map(math.radians, (a, b, c, d))
    ang = math.acos(math.sin(p1) * math.sin(p2) + math.cos(p1) * math.cos(p2) * math.cos(l2 - l1))
    assert rt.gc_distance_m(a, b, c, d) == pytest.approx(R * ang, rel=1e-9)


@pytest.mark.independent
def test_points_along_legs_lie_on_their_lines():
    a, b = (42.5, -50.0), (47.0, -35.0)
    f = np.linspace(0, 1, 11)
    lat, lon, crs = rt.gc_point(*a, *b, f)
    total = rt.gc_distance_m(*a, *b)
    # distance from the start grows linearly with the fraction; end point reached
    np.testing.assert_allclose(rt.gc_distance_m(a[0], a[1], lat, lon), f * total, rtol=1e-9,
                               atol=1e-6)
    assert (lat[-1], lon[-1]) == pytest.approx(b)
    # every point lies on the great circle: its unit vector is normal to the circle's pole
    def vec(la, lo):
        la, lo = np.radians(la), np.radians(lo)
        return np.stack([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)], -1)
    pole = np.cross(vec(*a), vec(*b))
    np.testing.assert_allclose(vec(lat, lon) @ pole, 0.0, atol=1e-12)
    # the course along a great circle is the initial course towards the end point
    np.testing.assert_allclose(crs[:-1], rt.gc_course_deg(lat[:-1], lon[:-1], *b), atol=1e-9)
    # rhumb line: constant course, distance linear in the fraction, the Mercator line
    lat, lon, crs = rt.rhumb_point(*a, *b, f)
    np.testing.assert_allclose(crs, rt.rhumb_course_deg(*a, *b))
    np.testing.assert_allclose(rt.rhumb_distance_m(a[0], a[1], lat, lon),
                               f * rt.rhumb_distance_m(*a, *b), rtol=1e-9, atol=1e-6)
    y = np.log(np.tan(np.pi / 4 + np.radians(lat) / 2))
    slope = np.diff(lon) / np.diff(y)
    np.testing.assert_allclose(slope, slope[0], rtol=1e-9)
    np.testing.assert_allclose(rt.rhumb_course_deg(lat[:-1], lon[:-1], lat[1:], lon[1:]),
                               crs[:-1], atol=1e-7)


@pytest.mark.independent
def test_rhumb_line_across_the_date_line():
    _, lon, _ = rt.rhumb_point(30.0, 170.0, 30.0, -170.0, np.array([0.5]))
    assert abs(abs(lon[0]) - 180.0) < 1e-9
    assert rt.rhumb_distance_m(30, 170, 30, -170) == pytest.approx(
        R * math.cos(math.radians(30)) * math.radians(20))


# ----------------------------------------------------------------------------------------------
# RTZ
@pytest.mark.regression
@pytest.mark.parametrize("version", ["1.0", "1.1", "1.2"])
def test_rtz_versions_without_schedule(tmp_path, version):
    r = rt.read_rtz(write(tmp_path, rtz(version, info="")))
    assert r.version == version
    assert [w.id for w in r.waypoints] == ["1", "2", "3"]
    assert r.waypoints[1].leg.geometry == "orthodrome"
    assert r.waypoints[2].leg.geometry == "loxodrome"
    assert r.waypoints[2].leg.speed_max_kn == 20.0
    assert math.isnan(r.vessel_gm_m) and not r.schedules
    with pytest.raises(rt.RouteFileError, match="departure"):
        rt.plan_voyage(r)
    t0 = rt.parse_time("2027-01-10T00:00Z")
    plan = rt.plan_voyage(r, departure_s=t0, speed_kn=16.0)
    legs = r.leg_lengths_m()
    assert legs[0] == pytest.approx(rt.gc_distance_m(50, -10, 50, -20))
    assert legs[1] == pytest.approx(rt.rhumb_distance_m(50, -20, 45, -30))
    assert plan.arrival_s - t0 == pytest.approx(legs.sum() / (16.0 * rt.KNOT))


@pytest.mark.regression
def test_rtz_manual_schedule_and_route_info(tmp_path):
    r = rt.read_rtz(write(tmp_path, rtz("1.1", schedule=MANUAL)))
    assert r.vessel_gm_m == 1.8 and r.vessel_max_roll_deg == 22.0
    plan = rt.plan_voyage(r)
    legs = r.leg_lengths_m()
    t0 = rt.parse_time("2027-01-10T06:00:00Z")
    np.testing.assert_allclose(plan.leg_speed_kn, [15.0, 12.0])
    assert plan.arrive_s[1] == pytest.approx(t0 + legs[0] / (15 * rt.KNOT))
    assert plan.arrive_s[2] == pytest.approx(plan.arrive_s[1] + legs[1] / (12 * rt.KNOT))
    # a later departure shifts everything
    p2 = rt.plan_voyage(r, departure_s=t0 + 7200)
    np.testing.assert_allclose(p2.arrive_s - plan.arrive_s, 7200.0)


@pytest.mark.regression
def test_rtz_calculated_schedule_with_stay(tmp_path):
    r = rt.read_rtz(write(tmp_path, rtz("1.2", schedule=CALCULATED)))
    plan = rt.plan_voyage(r)
    assert plan.arrive_s[1] == rt.parse_time("2027-01-11T00:00:00Z")
    assert plan.depart_s[1] == rt.parse_time("2027-01-11T02:00:00Z")
    assert plan.arrive_s[2] == rt.parse_time("2027-01-12T07:30:00Z")
    legs = r.leg_lengths_m()
    assert plan.leg_speed_kn[0] == pytest.approx(legs[0] / 18 / 3600 / rt.KNOT)
    # positions: at the waypoints on time, stationary during the stay, course of the leg
    t = np.array([plan.departure_s, plan.arrive_s[1], plan.arrive_s[1] + 3600,
                  plan.depart_s[1] + 3600, plan.arrival_s])
    pos = rt.positions_at(plan, t)
    assert (pos["lat_deg"][0], pos["lon_deg"][0]) == pytest.approx((50.0, -10.0))
    assert (pos["lat_deg"][1], pos["lon_deg"][1]) == pytest.approx((50.0, -20.0))
    assert (pos["lat_deg"][2], pos["lon_deg"][2]) == pytest.approx((50.0, -20.0))
    assert pos["speed_kn"][2] == 0.0 and not pos["sailing"][2]
    assert pos["leg"][3] == 1 and pos["sailing"][3]
    assert pos["course_deg"][3] == pytest.approx(rt.rhumb_course_deg(50, -20, 45, -30))
    assert (pos["lat_deg"][4], pos["lon_deg"][4]) == pytest.approx((45.0, -30.0))
    # outside the voyage: no position
    out = rt.positions_at(plan, [plan.departure_s - 60, plan.arrival_s + 60])
    assert (out["leg"] == -1).all() and np.isnan(out["lat_deg"]).all()


@pytest.mark.regression
def test_default_waypoint_leg_and_sample_structure(tmp_path):
    wps = [("11", "A", 36.48, 140.63, ""), ("2", "B", 36.46, 140.65, ""),
           ("43", "C", 40.68, -137.58, '<leg geometryType="Loxodrome"/>')]
    text = rtz("1.2", wps, default_leg='<leg geometryType="Orthodrome" speedMax="18"/>')
    r = rt.read_rtz(write(tmp_path, text))
    assert [w.leg.geometry for w in r.waypoints[1:]] == ["orthodrome", "loxodrome"]
    assert r.waypoints[2].leg.speed_max_kn == 18.0
    # a leg across the date line: the shorter way round
    assert r.leg_lengths_m()[1] < 0.5 * math.pi * R


@pytest.mark.regression
@pytest.mark.parametrize("mutate, field, value", [
    (lambda t: t.replace('lat="45.0"', 'lat="95.0"'), "waypoint id=3", "95.0"),
    (lambda t: t.replace('lon="-20.0"', 'lon="abc"'), "position/@lon", "abc"),
    (lambda t: t.replace('geometryType="Orthodrome"', 'geometryType="GreatCircle"'),
     "geometryType", "GreatCircle"),
    (lambda t: t.replace('<waypoint id="3"', '<waypoint id="2"'), "duplicate", "2"),
    (lambda t: t.replace('waypointId="3" speed', 'waypointId="9" speed'), "waypointId", "9"),
    (lambda t: t.replace('etd="2027-01-10T06:00:00Z"', 'etd="10/01/2027"'), "@etd",
     "10/01/2027"),
    (lambda t: t.replace("RTZ/1/1", "RTZ/9/9"), "xmlns", "RTZ/9/9"),
    (lambda t: t.replace('vesselMaxRoll="22"', 'vesselMaxRoll="-3"'), "vesselMaxRoll", "-3"),
    (lambda t: t.replace("</waypoints>", ""), "XML", None),
])
def test_rtz_errors_name_file_element_and_value(tmp_path, mutate, field, value):
    p = write(tmp_path, mutate(rtz("1.1", schedule=MANUAL)), "bad.rtz")
    with pytest.raises(rt.RouteFileError) as e:
        rt.read_rtz(p)
    msg = str(e.value)
    assert "bad.rtz" in msg and field in msg
    if value is not None:
        assert value in msg


# ----------------------------------------------------------------------------------------------
# CSV
@pytest.mark.regression
def test_csv_route_with_speeds_and_eta(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("name,lat,lon,speed_kn,etd,geometry\n"
                 "A,50,-10,,2027-01-10T06:00Z,\nB,50,-20,14,,orthodrome\nC,45,-30,10,,\n")
    r = rt.read_route(p)
    assert r.version == "csv" and [w.name for w in r.waypoints] == ["A", "B", "C"]
    assert r.waypoints[1].leg.geometry == "orthodrome"
    plan = rt.plan_voyage(r)
    np.testing.assert_allclose(plan.leg_speed_kn, [14.0, 10.0])
    assert plan.departure_s == rt.parse_time("2027-01-10T06:00Z")
    # without speeds or times: a departure and a speed are needed
    q = tmp_path / "q.csv"
    q.write_text("lat_deg,lon_deg\n50,-10\n50,-20\n")
    r2 = rt.read_route(q)
    assert not r2.schedules
    plan2 = rt.plan_voyage(r2, departure_s=0.0, speed_kn=10.0)
    assert plan2.arrival_s == pytest.approx(rt.rhumb_distance_m(50, -10, 50, -20) / (10 * rt.KNOT))


@pytest.mark.regression
@pytest.mark.parametrize("text, field", [
    ("lat,lon\n50,-10\n91,-20\n", "row 3, column lat"),
    ("lat,lon,speed_kn\n50,-10,\n50,-20,fast\n", "row 3, column speed"),
    ("latitude,x\n50,-10\n", "lon"),
    ("lat,lon\n50,-10\n", "two waypoints"),
])
def test_csv_errors(tmp_path, text, field):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(rt.RouteFileError) as e:
        rt.read_route(p)
    assert "bad.csv" in str(e.value) and field in str(e.value)


@pytest.mark.regression
def test_leg_speed_change_and_delay(tmp_path):
    r = rt.read_rtz(write(tmp_path, rtz("1.1", schedule=MANUAL)))
    plan = rt.plan_voyage(r)
    p2 = rt.with_leg_speed(plan, 1, 8.0)
    assert p2.arrive_s[1] == plan.arrive_s[1]
    assert p2.arrive_s[2] - p2.depart_s[1] == pytest.approx(plan.leg_length_m[1] / (8 * rt.KNOT))
    p3 = rt.delayed(plan, 3600.0)
    np.testing.assert_allclose(p3.arrive_s - plan.arrive_s, 3600.0)


@pytest.mark.regression
def test_stay_at_a_waypoint(tmp_path):
    assert rt._duration_s("P1DT6H30M", source="x", field="stay") == 109800.0
    with pytest.raises(rt.RouteFileError, match="xs:duration"):
        rt._duration_s("2 hours", source="x", field="stay")
    text = rtz("1.2", schedule=MANUAL.replace('waypointId="2" speed="15"',
                                                'waypointId="2" speed="15" stay="PT3H"'))
    plan = rt.plan_voyage(rt.read_rtz(write(tmp_path, text)))
    assert plan.depart_s[1] - plan.arrive_s[1] == 3 * 3600.0
    assert plan.arrive_s[2] - plan.depart_s[1] == pytest.approx(
        plan.leg_length_m[1] / (12 * rt.KNOT))
