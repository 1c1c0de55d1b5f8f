"""Pure-Python tests of the view logic: angles, Circ.1228 zones, interpolation, cells,
recommendations, the smallest safe GM and the honesty checks (no Panel, no server)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from polarguide.cube import query as query_mod
from polarguide.guidance import advice
from polarguide.guidance import checks as checks_mod
from polarguide.guidance import loading as loading_office
from polarguide.rules import circ1228 as circ1228_mod
from polarguide import units as units_mod
from polarguide import units
from polarguide.constants import G, KNOT
from polarguide.risk.zones import CAPSIZE, CAUTION, DANGER, NO_DATA, SAFE, Thresholds

from synthetic_cube import synthetic_cube, write_synthetic_cube  # noqa: E402  (tests/ on path)

LPP = 262.0


@pytest.fixture(scope="module")
def cube_path(tmp_path_factory):
    return write_synthetic_cube(tmp_path_factory.mktemp("cube") / "syn.nc")


@pytest.fixture(scope="module")
def guide(cube_path):
    return query_mod.load_guide(cube_path)


def make_slice(roll, speeds=(0.0, 10.0, 20.0), headings=(0.0, 45.0, 90.0, 135.0, 180.0),
               pcap=None, in_range=True):
    roll = np.asarray(roll, float)
    pc = np.zeros_like(roll) if pcap is None else np.asarray(pcap, float)
    return query_mod.PolarSlice("test", 1.5, 5.0, 11.0, np.asarray(speeds, float),
                        np.asarray(headings, float), roll, pc, 25.0, in_range)


# ----------------------------------------------------------------------------------------------
# angles: wave heading <-> relative bearing <-> screen angle, all through units.py
@pytest.mark.regression
@pytest.mark.parametrize("course, wave_from, mu, rel, screen", [
    (0.0, 0.0, 180.0, 0.0, 0.0),        # steaming into the waves: head seas, drawn at the top
    (180.0, 0.0, 0.0, 180.0, 180.0),    # waves from astern: following seas, at the bottom
    (90.0, 0.0, 90.0, 270.0, 90.0),     # waves from port beam, vector drawn to the right
    (270.0, 0.0, 90.0, 90.0, 270.0),    # waves from starboard beam, vector to the left
    (45.0, 0.0, 135.0, 315.0, 45.0),    # bow seas from port
    (20.0, 350.0, 150.0, 330.0, 30.0),  # across north
])
def test_angle_conventions(course, wave_from, mu, rel, screen):
    assert float(units.wave_heading_from_true(course, wave_from)) == pytest.approx(mu)
    assert float(units.relative_wave_bearing(course, wave_from)) == pytest.approx(rel)
    th = float(units.screen_angle_from_true(course, wave_from))
    assert th == pytest.approx(screen)
    # round trips: screen -> wave heading and -> true course
    assert float(units.wave_heading_from_screen(th)) == pytest.approx(mu)
    assert float(units.course_from_screen(th, wave_from)) == pytest.approx(course % 360)
    # the screen point: y is the speed component into the waves, V cos(alpha), alpha = 180 - mu
    x, y = units_mod.polar_xy(10.0, th)
    assert float(y) == pytest.approx(10.0 * math.cos(math.radians(180.0 - mu)))
    assert float(x) == pytest.approx(10.0 * math.sin(math.radians(th)))


@pytest.mark.regression
def test_screen_to_math_angle():
    # up = +y = pi/2 anticlockwise from +x; right (90 on the compass) = 0; left = pi
    np.testing.assert_allclose(units_mod.screen_to_math_rad([0, 90, 180, 270]),
                               [np.pi / 2, 0, -np.pi / 2, -np.pi])


@pytest.mark.regression
def test_both_screen_halves_of_a_wave_heading():
    right, left = units.screen_angles_from_wave_heading(150.0)
    assert float(right) == pytest.approx(30.0) and float(left) == pytest.approx(330.0)
    assert float(units.wave_heading_from_screen(right)) == pytest.approx(150.0)
    assert float(units.wave_heading_from_screen(left)) == pytest.approx(150.0)


@pytest.mark.regression
@pytest.mark.parametrize("course, wave_from, words", [
    (0, 0, "head seas"), (180, 0, "following seas"), (45, 0, "bow seas from port"),
    (315, 0, "bow seas from starboard"), (90, 0, "beam seas from port"),
    (150, 0, "quartering seas from port"), (210, 0, "quartering seas from starboard")])
def test_sea_description(course, wave_from, words):
    assert advice.sea_description(course, wave_from) == words


# ----------------------------------------------------------------------------------------------
# Circ.1228 against methods-reference §2.3
@pytest.mark.independent
def test_resonance_line_circ1228_form_hand_examples():
    # TW = 12 s, TR = 25 s: V cos(alpha) = 3 TW (TW / (k TR) - 1)
    assert circ1228_mod.resonance_line_kn(12.0, 25.0, 0.5, form="circ1228") == pytest.approx(-1.44)
    assert circ1228_mod.resonance_line_kn(12.0, 25.0, 1.0, form="circ1228") == pytest.approx(-18.72)


@pytest.mark.independent
def test_resonance_line_exact_form():
    # exact deep water: the factor 3 becomes g / (2 pi KNOT) = 3.034 -> -1.456 kn
    c = G / (2 * math.pi * KNOT)
    assert c == pytest.approx(3.034, abs=1e-3)
    v = circ1228_mod.resonance_line_kn(12.0, 25.0, 0.5)
    assert v == pytest.approx(c * 12.0 * (12.0 / 12.5 - 1.0))
    assert v == pytest.approx(-1.456, abs=1e-3)
    # on that line the exact encounter period is TR/2: following seas (mu = 0), V = 1.456 kn
    assert float(circ1228_mod.encounter_period_s(12.0, -v, 0.0)) == pytest.approx(12.5, rel=1e-9)


@pytest.mark.independent
@pytest.mark.parametrize("tw, v, alpha, te_exact", [
    (12, 15, 0, 8.499), (12, 15, 180, 20.404), (10, 20, 30, 6.367), (14, 10, 150, 17.584)])
def test_encounter_period_table(tw, v, alpha, te_exact):
    # methods-reference §2.3 "exact" column; it was computed with g = 9.81 (the code uses the
    # standard 9.80665), hence differences up to 0.005 s
    mu = 180.0 - alpha               # Circ.1228's alpha = 0 in head seas
    assert float(circ1228_mod.encounter_period_s(tw, v, mu)) == pytest.approx(te_exact, abs=6e-3)
    # and the Circ.1228 form is within 1 % of the exact value
    te_1228 = 3 * tw**2 / (3 * tw + v * math.cos(math.radians(alpha)))
    assert te_1228 == pytest.approx(float(circ1228_mod.encounter_period_s(tw, v, mu)), rel=0.01)


@pytest.mark.regression
def test_parametric_zone_and_tolerance():
    tw, tr = 12.0, 25.0
    v_line = -circ1228_mod.resonance_line_kn(tw, tr, 0.5)            # following-seas speed on the line
    z = circ1228_mod.circ1228_zones(tw, [v_line, 10.0], [0.0, 0.0], tr, LPP, 5.0, tolerance=0.1)
    assert z["parametric"].tolist() == [True, False]     # 10 kn following: TE = 16.3 s
    z = circ1228_mod.circ1228_zones(tw, 0.0, 0.0, tr, LPP, 5.0, tolerance=0.1)
    assert bool(z["parametric"])                          # at rest TE = TW = 12 s: 4 % off
    z = circ1228_mod.circ1228_zones(tw, 0.0, 0.0, tr, LPP, 5.0, tolerance=0.05)
    assert bool(z["parametric"])                          # ... inside a 5 % band
    z = circ1228_mod.circ1228_zones(tw, 0.0, 0.0, tr, LPP, 5.0, tolerance=0.03)
    assert not bool(z["parametric"])
    # synchronous line at 18.9 kn in following seas (TE = TR = 25 s)
    v_sync = -circ1228_mod.resonance_line_kn(tw, tr, 1.0)
    assert v_sync == pytest.approx(3.034 * 12 * 0.52, abs=0.01)      # 18.93 (1228 form: 18.72)
    z = circ1228_mod.circ1228_zones(tw, v_sync, 0.0, tr, LPP, 5.0)
    assert bool(z["synchronous"]) and not bool(z["parametric"])
    # no roll period (GM outside the cube): the TR zones are not claimed
    z = circ1228_mod.circ1228_zones(tw, v_sync, 0.0, float("nan"), LPP, 5.0)
    assert not bool(z["synchronous"])


@pytest.mark.regression
def test_successive_high_waves_conditions():
    tw = 12.0                     # lambda = 224.8 m > 0.8 L = 209.6 m
    assert G * tw**2 / (2 * math.pi) > 0.8 * LPP
    # 4/3 <= V cos(180 - alpha) / TW <= 2 (Circ.1228 form); exact: 1.349..2.023 TW
    v = np.array([10.0, 17.0, 20.0, 24.0, 26.0])
    z = circ1228_mod.circ1228_zones(tw, v, 0.0, 25.0, LPP, 11.0)      # Hs 11 m > 0.04 L = 10.48 m
    assert z["high_waves"].tolist() == [False, True, True, True, False]
    z = circ1228_mod.circ1228_zones(tw, v, 0.0, 25.0, LPP, 10.0)      # Hs below 0.04 L: not applicable
    assert not z["high_waves"].any()
    z = circ1228_mod.circ1228_zones(10.0, v, 0.0, 25.0, LPP, 11.0)    # lambda = 156 m < 0.8 L
    assert not z["high_waves"].any()


@pytest.mark.regression
def test_surf_riding():
    vmin = 1.8 * math.sqrt(LPP)                             # 29.1 kn in following seas
    z = circ1228_mod.circ1228_zones(12.0, [30.0, 28.0, 35.0, 33.0, 40.0], [0.0, 0.0, 30.0, 30.0, 50.0],
                         25.0, LPP, 5.0)
    assert vmin == pytest.approx(29.14, abs=0.01)
    # 35 cos 30 = 30.3 > 29.1; 33 cos 30 = 28.6 < 29.1; mu = 50 is outside 135 < alpha < 225
    assert z["surf_riding"].tolist() == [True, False, True, False, False]


@pytest.mark.equivalence
def test_bands_match_point_zones():
    """The drawn bands (y = V cos alpha intervals) agree with the point-wise zones."""
    tw, tr, hs = 12.0, 25.0, 11.0
    bands = circ1228_mod.circ1228_bands(tw, tr, LPP, hs, tolerance=0.1)
    keys = {b["key"] for b in bands}
    assert keys == {"parametric", "synchronous", "high_waves", "surf_riding"}
    v, mu = np.meshgrid(np.linspace(0, 40, 81), np.linspace(0, 180, 73))
    zones = circ1228_mod.circ1228_zones(tw, v, mu, tr, LPP, hs, tolerance=0.1)
    y = -v * np.cos(np.deg2rad(mu))
    x = v * np.sin(np.deg2rad(mu))
    for key in keys:
        inside = np.zeros(v.shape, bool)
        for b in bands:
            if b["key"] == key:
                m = (y >= b["y_lo"]) & (y <= b["y_hi"])
                if b["cone"]:
                    m &= np.abs(x) <= -y
                inside |= m
        edge = np.zeros(v.shape, bool)       # skip points within 1e-6 kn of a band edge
        for b in bands:
            edge |= (np.abs(y - b["y_lo"]) < 1e-6) | (np.abs(y - b["y_hi"]) < 1e-6)
        np.testing.assert_array_equal(inside[~edge], zones[key][~edge], err_msg=key)


# ----------------------------------------------------------------------------------------------
# interpolation, cells, zones
@pytest.mark.regression
def test_interpolation_linear_in_gm_hs_tp(guide):
    ds = synthetic_cube()
    guide = query_mod.CubeGuide(ds)
    guide.interpolation = "linear"            # the comparison rule
    roll = ds["max_roll_deg"].sel(loading="full load")
    s = guide.query("full load", 1.75, 5.0, 11.0)         # midway between GM 1.5 and 2.0
    expect = 0.5 * (roll.sel(gm_m=1.5, hs_m=5.0, tp_s=11.0) + roll.sel(gm_m=2.0, hs_m=5.0,
                                                                        tp_s=11.0))
    np.testing.assert_allclose(s.max_roll_deg, expect.values, rtol=1e-6)
    s = guide.query("full load", 1.5, 5.0, 11.0)          # on a node: the node
    np.testing.assert_allclose(s.max_roll_deg,
                               roll.sel(gm_m=1.5, hs_m=5.0, tp_s=11.0).values, rtol=1e-6)
    s = guide.query("full load", 2.0, 4.0, 12.0)          # linear in Hs and Tp too
    r = roll.sel(gm_m=2.0)
    expect = 0.25 * sum(r.sel(hs_m=h, tp_s=t) for h in (3.0, 5.0) for t in (11.0, 13.0))
    np.testing.assert_allclose(s.max_roll_deg, expect.values, rtol=1e-6)
    tr = ds["natural_roll_period_s"].sel(loading="full load")
    assert guide.roll_period_at("full load", 1.75) == pytest.approx(
        0.5 * float(tr.sel(gm_m=1.5) + tr.sel(gm_m=2.0)), rel=1e-6)


@pytest.mark.regression
@pytest.mark.parametrize("gm, hs, tp, code", [
    (3.0, 5.0, 11.0, "gm_m_out_of_range"), (0.5, 5.0, 11.0, "gm_m_out_of_range"),
    (1.5, 9.0, 11.0, "hs_m_out_of_range"), (1.5, 5.0, 17.0, "tp_s_out_of_range"),
    (None, 5.0, 11.0, "gm_m_out_of_range")])
def test_out_of_range_is_no_data_never_safe(guide, gm, hs, tp, code):
    s = guide.query("full load", gm, hs, tp)
    assert not s.in_range
    assert code in {n.code for n in s.notes}
    assert np.isnan(s.max_roll_deg).all()
    assert (s.cell_zones() == NO_DATA).all()
    assert (s.zone_at([0, 8, 16], [0, 90, 180]) == NO_DATA).all()
    a = advice.recommend(s, 0.0, 10.0, 0.0, min_speed_kn=5, max_speed_kn=24)
    assert a.status == "no_data" and a.options == []
    assert "safe" not in a.text.lower()
    text = " ".join(n.text for n in s.notes)
    assert ("outside the cube" in text or "missing" in text) and "no zone is assessed" in text


@pytest.mark.regression
def test_unknown_loading(guide):
    s = guide.query("ballast", 1.5, 5.0, 11.0)
    assert not s.in_range and s.notes[0].code == "unknown_loading"


@pytest.mark.regression
def test_worst_zone_order():
    assert int(query_mod.worst_zone(SAFE, CAUTION)) == CAUTION
    assert int(query_mod.worst_zone(CAUTION, NO_DATA)) == NO_DATA     # unknown may hide danger
    assert int(query_mod.worst_zone(NO_DATA, DANGER)) == DANGER       # a known danger is said as such
    assert int(query_mod.worst_zone(DANGER, CAPSIZE, SAFE)) == CAPSIZE


@pytest.mark.regression
def test_cells_take_the_worst_corner_and_borders_the_worst_cell():
    roll = np.full((3, 5), 5.0)
    roll[0, 0] = 30.0                         # one danger node at 0 kn, following seas
    roll[2, 4] = np.nan                       # no data at 20 kn, head seas
    roll[1, 2] = 18.0                         # caution node at 10 kn, beam seas
    s = make_slice(roll)
    cz = s.cell_zones()
    assert cz.shape == (2, 4)
    assert cz[0, 0] == DANGER and cz[1, 3] == NO_DATA
    assert cz[0, 1] == CAUTION and cz[1, 1] == CAUTION and cz[0, 2] == CAUTION
    assert cz[0, 3] == SAFE
    assert int(s.zone_at(5.0, 150.0)) == SAFE
    assert int(s.zone_at(10.0, 150.0)) == NO_DATA              # border with the no-data cell
    assert int(s.zone_at(5.0, 45.0)) == DANGER                 # border of danger and caution
    assert int(s.zone_at(25.0, 150.0)) == NO_DATA              # faster than the cube
    r, _ = s.cell_values()
    assert r[0, 0] == 30.0 and r[1, 2] == 18.0                 # worst corner
    assert r[1, 3] == 5.0                                      # worst known corner (one NaN)


@pytest.mark.regression
def test_capsize_zone():
    roll = np.full((3, 5), 5.0)
    pcap = np.zeros((3, 5))
    pcap[1, 1] = 0.2
    s = make_slice(roll, pcap=pcap)
    assert int(s.zone_at(5.0, 30.0)) == CAPSIZE


# ----------------------------------------------------------------------------------------------
# recommendations
@pytest.mark.regression
def test_course_change_hand_example():
    # danger in following and quartering seas (mu 0..45 nodes) at all speeds: the cells up to
    # mu = 90 are danger; mu > 90 is safe. From course 180 (waves from 0, mu = 0) a turn of D
    # gives mu = D; with the 5 deg margin the first safe course is D = 96 both ways.
    roll = np.full((3, 5), 5.0)
    roll[:, :2] = 30.0
    s = make_slice(roll)
    a = advice.recommend(s, 180.0, 8.0, 0.0, min_speed_kn=5.0, max_speed_kn=20.0)
    assert a.status == "change" and a.zone == DANGER
    by_kind = {o.kind: o for o in a.options}
    assert set(by_kind) == {"port", "starboard"}
    assert by_kind["starboard"].change == 96 and by_kind["starboard"].course_deg == 276
    assert by_kind["port"].change == 96 and by_kind["port"].course_deg == 84
    assert by_kind["port"].distance_kn == pytest.approx(2 * 8 * math.sin(math.radians(48)))
    assert "no safe speed" in a.text and "alter course 96° to starboard, to 276°" in a.text
    # without the margin the first safe course is just past the border (D = 91)
    a = advice.recommend(s, 180.0, 8.0, 0.0, min_speed_kn=5.0, max_speed_kn=20.0,
                    course_margin_deg=0.0, speed_margin_kn=0.0)
    assert {o.kind: o.change for o in a.options} == {"port": 91, "starboard": 91}


@pytest.mark.regression
def test_speed_change_hand_example():
    # danger only at 0 kn: the 0-10 kn cells are danger, 10-20 kn safe. The speed tolerance is
    # half the 10 kn grid step (5 kn): from 6 kn the first speed whose +-5 kn box clears 10 kn
    # is 15 kn, but changes below twice the tolerance (10 kn) are not offered: 16 kn.
    roll = np.full((3, 5), 5.0)
    roll[0, :] = 30.0
    s = make_slice(roll)
    assert advice.speed_tolerance_kn(s) == 5.0
    a = advice.recommend(s, 30.0, 6.0, 0.0, min_speed_kn=5.0, max_speed_kn=20.0)
    assert [o.kind for o in a.options] == ["faster"]
    o = a.options[0]
    assert o.speed_kn == 16.0 and o.change == 10.0 and o.course_deg == 30.0
    assert "increase speed to 16.0 kn" in a.text
    assert "±5° of course and ±5 kn of speed" in a.text and "not offered" in a.text
    # with a 0.5 kn tolerance stated by the caller: 11 kn (the box 10.5-11.5 kn is safe)
    a = advice.recommend(s, 30.0, 6.0, 0.0, min_speed_kn=5.0, max_speed_kn=20.0,
                         speed_margin_kn=0.5)
    assert a.options[0].speed_kn == 11.0
    assert any("no safe speed down to the minimum (steerage) speed 5 kn" in m
               for m in a.missing)
    # faster capped by the service speed: none if the service speed is 10 kn
    a = advice.recommend(s, 30.0, 6.0, 0.0, min_speed_kn=5.0, max_speed_kn=10.0)
    assert a.status == "no_safe_option" and a.options == []


@pytest.mark.regression
def test_slower_never_below_minimum_speed():
    speeds = (0.0, 4.0, 8.0, 12.0, 16.0, 20.0)
    roll = np.full((6, 5), 5.0)
    roll[3:, :] = 30.0                     # from 12 kn dangerous, up to 8 kn safe
    s = make_slice(roll, speeds=speeds)
    a = advice.recommend(s, 0.0, 16.0, 0.0, min_speed_kn=5.0, max_speed_kn=20.0)
    slower = [o for o in a.options if o.kind == "slower"]
    assert slower and all(o.speed_kn >= 5.0 for o in a.options)      # a slower option exists
    # its speed and the helmsman's margin (2 kn: half the 4 kn step) stay in the safe cells
    assert slower[0].speed_kn + advice.speed_tolerance_kn(s) <= 8.0 + 1e-9
    a = advice.recommend(s, 0.0, 16.0, 0.0, min_speed_kn=12.0, max_speed_kn=20.0)
    assert not any(o.kind == "slower" for o in a.options)


@pytest.mark.regression
def test_no_change_needed_when_safe_and_ranked_options(guide):
    s = guide.query("full load", 1.5, 5.0, 11.0)
    a = advice.recommend(s, 0.0, 14.5, 0.0, min_speed_kn=5.0, max_speed_kn=24.0)
    assert a.status == "no_change" and a.options == []
    assert a.text.startswith("No change needed")
    s = guide.query("full load", 1.2, 7.0, 11.0)
    a = advice.recommend(s, 180.0, 6.0, 0.0, min_speed_kn=5.0, max_speed_kn=24.0)
    assert a.status == "change" and a.zone in (DANGER, CAPSIZE)
    d = [o.distance_kn for o in a.options]
    assert d == sorted(d) and len(a.options) >= 2
    for o in a.options:                     # every target really is safe, margin included
        assert int(s.zone_at(o.speed_kn, o.heading_deg)) == SAFE
        assert 5.0 <= o.speed_kn <= 24.0


@pytest.mark.regression
def test_screening_named_in_advice(guide):
    s = guide.query("full load", 1.5, 7.0, 11.0)
    scr = lambda v, mu: {"parametric": np.ones(np.shape(v), bool)}  # noqa: E731
    a = advice.recommend(s, 180.0, 6.0, 0.0, min_speed_kn=5.0, max_speed_kn=24.0, screening=scr)
    assert a.options and all(o.screening == ("parametric",) for o in a.options)
    assert "still inside the Circ.1228 zone" in a.text


# ----------------------------------------------------------------------------------------------
# what-if and honesty
@pytest.mark.equivalence
def test_minimum_safe_gm_matches_brute_force(guide):
    for hs, tp, v, mu in [(7.0, 13.0, 8.0, 0.0), (7.0, 11.0, 8.0, 10.0), (5.0, 11.0, 16.0, 180.0)]:
        res = loading_office.minimum_safe_gm(guide, "full load", hs, tp, v, mu)
        gms = np.unique(np.concatenate([np.linspace(1.0, 2.5, 151), guide.gm_m]))
        safe = [int(guide.query("full load", x, hs, tp).zone_at(v, mu)) == SAFE for x in gms]
        runs, i = [], 0                     # safe runs of the brute-force grid, loadable only
        while i < len(gms):
            if safe[i]:
                j = i
                while j + 1 < len(gms) and safe[j + 1]:
                    j += 1
                if gms[j] - gms[i] >= loading_office.LOADABLE_GM_WIDTH_M - 1e-9:
                    runs.append((gms[i], gms[j]))
                i = j + 1
            else:
                i += 1
        if not runs:
            assert res.gm_m is None and res.safe_intervals == [], (hs, tp, v, mu)
            continue
        assert res.gm_m == pytest.approx(runs[0][0])
        assert res.safe_intervals[0][0] == res.gm_m
        assert all(b - a >= loading_office.LOADABLE_GM_WIDTH_M - 1e-9
                   for a, b in res.safe_intervals)


@pytest.mark.regression
def test_minimum_safe_gm_none_and_out_of_range(guide):
    res = loading_office.minimum_safe_gm(guide, "full load", 7.0, 11.0, 6.0, 0.0, Thresholds(1.0, 2.0))
    assert res.gm_m is None and "No loadable GM" in res.text
    res = loading_office.minimum_safe_gm(guide, "full load", 9.0, 11.0, 6.0, 0.0)
    assert res.gm_m is None and "not assessed" in res.text


@pytest.mark.regression
def test_check_inputs(guide):
    codes = {n.code for n in checks_mod.check_inputs(guide, "full load", 1.5, 5.0, 11.0, 14.0)}
    assert codes == set()
    codes = {n.code for n in checks_mod.check_inputs(guide, "full load", 3.0, 8.0, 11.0, 30.0)}
    assert codes == {"gm_m_out_of_range", "hs_m_out_of_range", "speed_out_of_range"}
    codes = {n.code for n in checks_mod.check_inputs(guide, "full load", 1.5, 5.0, 11.0, 3.0)}
    assert codes == {"speed_below_minimum"}
    codes = {n.code for n in checks_mod.check_inputs(guide, "full load", -0.2, 5.0, 11.0)}
    assert codes == {"gm_m_out_of_range", "gm_not_positive"}


@pytest.mark.regression
def test_check_ship_detects_another_ship(tmp_path, guide):
    assert checks_mod.check_ship(guide) == []              # no ship_path in the synthetic cube
    # same name as the demo ship, but a different ship file hash
    notes = checks_mod.check_ship(guide, "demo")
    assert [n.code for n in notes] == ["ship_file_changed"]
    other = query_mod.load_guide(write_synthetic_cube(tmp_path / "other.nc", ship_name="Other ship",
                                              lpp_m=200.0))
    codes = {n.code for n in checks_mod.check_ship(other, "demo")}
    assert codes == {"other_ship", "other_ship_lpp"}
    assert "Other ship" in checks_mod.check_ship(other, "demo")[0].text


@pytest.mark.regression
def test_load_guide_errors(tmp_path):
    from polarguide.errors import CubeFileError

    with pytest.raises(CubeFileError, match="not found"):
        query_mod.load_guide(tmp_path / "missing.nc")
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"this is not netCDF")
    with pytest.raises(CubeFileError, match="not a readable netCDF"):
        query_mod.load_guide(bad)


# ----------------------------------------------------------------------------------------------
# interpolation that follows the resonance; probability cubes; Hs below; roll limits
def _flag_rates(full, reduced, gms, tps):
    """Of the nodes the full cube puts at caution or worse at GMs/Tps missing from the reduced
    cube, the fraction the reduced cube's prediction also flags; and of its safe nodes, the
    fraction falsely raised."""
    hit = tot = raised = n_safe = 0
    for ld in full.loadings:
        for gm in gms:
            for tp in tps:
                for hs in full.hs_m:
                    truth = full.query(ld, gm, hs, tp).node_zones
                    pred = reduced.query(ld, gm, hs, tp).node_zones
                    assert not (pred == NO_DATA).any()
                    bad = truth != SAFE
                    hit += int((bad & (pred != SAFE)).sum())
                    tot += int(bad.sum())
                    raised += int((~bad & (pred != SAFE)).sum())
                    n_safe += int((~bad).sum())
    return hit / tot, raised / n_safe


@pytest.mark.regression
@pytest.mark.parametrize("layout", ["max_roll", "probability"])
def test_tuning_interpolation_follows_the_resonance(layout):
    full = query_mod.CubeGuide(synthetic_cube(gm=[1.0, 1.25, 1.5, 1.75, 2.0, 2.5],
                                      tp=[9.0, 10.0, 11.0, 12.0, 13.0, 15.0], layout=layout))
    reduced = query_mod.CubeGuide(synthetic_cube(layout=layout))          # GM 1, 1.5, 2, 2.5; Tp 9..15
    gms, tps = (1.25, 1.75, 1.5), (10.0, 12.0, 11.0)              # extra nodes and mixes
    flagged, raised = _flag_rates(full, reduced, gms, tps)
    reduced.interpolation = "linear"
    flagged_lin, _ = _flag_rates(full, reduced, gms, tps)
    assert flagged >= 0.95, flagged
    assert raised <= 0.25, raised
    assert flagged > flagged_lin                   # linear smears the resonance, tuning not


@pytest.mark.regression
def test_tuning_interpolation_exact_at_nodes_and_no_lower_than_neighbours(guide):
    ds = synthetic_cube()
    roll = ds["max_roll_deg"].sel(loading="full load")
    s = guide.query("full load", 1.5, 5.0, 11.0)
    np.testing.assert_allclose(s.max_roll_deg, roll.sel(gm_m=1.5, hs_m=5.0, tp_s=11.0).values,
                               rtol=1e-6)
    s = guide.query("full load", 1.7, 5.0, 12.0)
    corners = np.max([roll.sel(gm_m=a, hs_m=5.0, tp_s=b).values for a in (1.5, 2.0)
                      for b in (11.0, 13.0)], axis=0)
    assert np.all(s.max_roll_deg >= corners - 1e-4)         # the cube is float32


@pytest.mark.regression
def test_tuning_matched_speed_has_the_same_tuning_ratio():
    gd = query_mod.CubeGuide(synthetic_cube())
    tp, tr, tpn, trn = 11.0, 30.0, 13.0, 26.0
    sp, hd = gd.speed_kn, gd.heading_deg
    # a polar whose value is its own speed: reading it returns the matched speed v'
    vals = [np.repeat(sp[:, None], hd.size, axis=1)]
    (v2,) = gd._tuning_matched(vals, tp, tr, tpn, trn)
    mu = np.broadcast_to(hd[None, :], v2.shape)
    vv = np.broadcast_to(sp[:, None], v2.shape)
    ok = np.isfinite(v2)
    assert ok.sum() > 10
    te = circ1228_mod.encounter_period_s(tp, vv[ok], mu[ok])
    te2 = circ1228_mod.encounter_period_s(tpn, v2[ok], mu[ok])
    np.testing.assert_allclose(te / tr, te2 / trn, rtol=1e-9)


@pytest.mark.regression
def test_probability_cube_uses_the_upper_bounds():
    from polarguide.risk.zones import classify_probability

    ds = synthetic_cube(layout="probability")
    gd = query_mod.CubeGuide(ds)
    assert gd.layout == "probability"
    thr = gd.thresholds("full load", 15.0, 25.0)
    assert thr.exposure_h == pytest.approx(3.0) and thr.p_limit == pytest.approx(0.1)
    s = gd.query("full load", 1.5, 5.0, 11.0, thr)
    pu = ds["p_exceed_upper"].sel(loading="full load", gm_m=1.5, hs_m=5.0, tp_s=11.0)
    pu = pu.transpose("speed_kn", "heading_deg", "threshold_deg").values
    pc = ds["p_capsize"].sel(loading="full load", gm_m=1.5, hs_m=5.0, tp_s=11.0).values
    expect = classify_probability(pu[..., 1], pu[..., 3], pc, thr)     # 15 and 25 deg
    np.testing.assert_array_equal(s.node_zones, expect)
    # 22 deg is not tabulated: the 20 deg probability is used (conservative)
    s22 = gd.query("full load", 1.5, 5.0, 11.0, Thresholds(15.0, 22.0))
    np.testing.assert_array_equal(s22.node_zones,
                                  classify_probability(pu[..., 1], pu[..., 2], pc,
                                                       Thresholds(15.0, 22.0)))
    # below the lowest tabulated angle: not assessed, and said
    s5 = gd.query("full load", 1.5, 5.0, 11.0, Thresholds(5.0, 25.0))
    assert (s5.node_zones == NO_DATA).all() and not s5.in_range
    assert any(n.code == "threshold_below_cube" for n in s5.notes)
    a = advice.recommend(s5, 0.0, 12.0, 0.0, min_speed_kn=5.0, max_speed_kn=24.0)
    assert a.status == "no_data" and "lowest tabulated roll angle 10 deg" in a.text


@pytest.mark.regression
def test_hs_below_the_cube_is_assessed_at_the_lowest_height(guide):
    low = guide.query("full load", 1.5, 1.5, 11.0)
    at = guide.query("full load", 1.5, 3.0, 11.0)
    assert low.in_range
    np.testing.assert_array_equal(low.node_zones, at.node_zones)
    note = [n for n in low.notes if n.code == "hs_below_cube"]
    assert note and "assessed at 3 m" in note[0].text
    assert not guide.query("full load", 1.5, 0.0, 11.0).in_range      # no sea is no input


@pytest.mark.regression
def test_loading_roll_limit_is_the_default_danger_angle():
    gd = query_mod.CubeGuide(synthetic_cube(max_roll_by_loading={"full load": 22.0}))
    assert gd.thresholds("full load").danger_deg == 22.0
    assert gd.thresholds("light load").danger_deg == 25.0
    assert gd.thresholds("full load", danger_deg=30.0).danger_deg == 30.0
    t = query_mod.thresholds_for_loading(Thresholds(15.0, 25.0), "full load", {"full load": 12.0})
    assert t.danger_deg == 12.0 and t.caution_deg < 12.0


@pytest.mark.regression
def test_probability_cube_advice_speaks_in_chances():
    gd = query_mod.CubeGuide(synthetic_cube(layout="probability"))
    thr = gd.thresholds("full load")
    s = gd.query("full load", 1.2, 7.0, 11.0, thr)
    a = advice.recommend(s, 180.0, 6.0, 0.0, min_speed_kn=5.0, max_speed_kn=24.0)
    assert a.zone != SAFE and "chance of roll > 15° within 3 h at most" in a.text
    pu = s.p_upper_at(6.0, 0.0, 15.0)
    assert f"{100 * pu:.3g} %" in a.text.split("\n")[0]
    assert 0.1 <= pu <= 1.0
    safe = [o for o in a.options]
    assert safe and all(s.p_upper_at(o.speed_kn, o.heading_deg, 15.0) < 0.1 for o in safe)
