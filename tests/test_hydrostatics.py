"""Hydrostatics against closed forms (box barge, V-section prism) and behaviour in waves."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import polarguide as pg
from polarguide.ship import hydrostatics as H
from polarguide.ship import sections
from polarguide.ship.hull import Hull, box_hull

L, B, D, T = 100.0, 20.0, 10.0, 6.0


@pytest.fixture(scope="module")
def box():
    return box_hull(L, B, D, 201)


@pytest.mark.independent
def test_box_upright_closed_form(box):
    """Box barge against closed forms: V = L B T, KB = T/2, BM = B^2 / 12 T, BML = L^2 / 12 T,
    A_W = L B."""
    up = H.upright_particulars(box, T)
    assert_allclose(up.volume_m3, L * B * T, rtol=1e-12)
    assert_allclose(up.lcb_m, L / 2, rtol=1e-12)
    assert_allclose(up.kb_m, T / 2, rtol=1e-12)
    assert_allclose(up.bm_m, B ** 2 / (12 * T), rtol=1e-12)
    assert_allclose(up.bml_m, L ** 2 / (12 * T), rtol=1e-4)   # trapezoid over 201 stations
    assert_allclose(up.waterplane_area_m2, L * B, rtol=1e-12)


@pytest.mark.independent
def test_box_gz_wall_sided_formula(box):
    """Box GZ against the wall-sided formula sin(phi) (GM + BM tan^2(phi) / 2) below the deck
    edge."""
    kg = 7.0
    up = H.upright_particulars(box, T)
    gm = up.km_m - kg
    heel = np.deg2rad(np.arange(0.0, 21.0, 1.0))  # deck edge immerses at atan(4/10) = 21.8 deg
    c = H.stability_curve(box, up.volume_m3, up.lcb_m, kg, heel)
    wall_sided = np.sin(heel) * (gm + 0.5 * up.bm_m * np.tan(heel) ** 2)
    assert_allclose(c.gz_m, wall_sided, atol=1e-9)
    # the slope at the origin is GM
    assert_allclose(c.gz_m[1] / np.sin(heel[1]), gm, rtol=1e-3)


@pytest.mark.independent
def test_box_deck_edge_and_vanishing_angles(box):
    """Box deck-edge angle atan((D - T) / (B / 2)) and vanishing angle against the exact
    geometry written here."""
    up = H.upright_particulars(box, T)
    c = H.full_stability_curve(box, up.volume_m3, up.lcb_m, 7.0, step_deg=0.5)
    # measured 0.0003 deg off the closed form; bound about three times that
    assert_allclose(np.rad2deg(c.deck_edge_immersion_rad), np.rad2deg(np.arctan((D - T) / (B / 2))),
                    atol=1e-3)
    # beyond the deck edge the exact box GZ (closed form below) vanishes where the formula does
    phi = np.deg2rad(np.linspace(50.0, 65.0, 301))
    gz = _box_gz_exact(phi, 7.0)
    avs = phi[np.argmax(gz < 0)]
    # the reference is the first node of a 0.05 deg grid past the root (measured 0.023 deg apart):
    # the bound is that grid step
    assert_allclose(c.vanishing_rad, avs, atol=np.deg2rad(0.05))


def _box_gz_exact(phi, kg):
    """GZ of the box with deck edge immersed and bilge emerged (trapezoid section), by geometry."""
    out = []
    for p in phi:
        # waterline through the section centre line at height c: find c for area B*T by bisection
        lo, hi = -50.0, 50.0
        for _ in range(60):
            c = 0.5 * (lo + hi)
            poly = _clip_rect(c, p)
            a = _area(poly)
            lo, hi = (c, hi) if a < B * T else (lo, c)
        poly = _clip_rect(c, p)
        a = _area(poly)
        cy, cz = _centroid(poly)
        kn = -cy * np.cos(p) + cz * np.sin(p)
        out.append(kn - kg * np.sin(p))
    return np.array(out)


def _clip_rect(c, p):
    rect = [(B / 2, 0.0), (B / 2, D), (-B / 2, D), (-B / 2, 0.0)]
    f = lambda q: c - (q[0] * np.sin(p) + q[1] * np.cos(p))  # >= 0 submerged  # noqa: E731
    out = []
    for i in range(4):
        a, b = rect[i], rect[(i + 1) % 4]
        fa, fb = f(a), f(b)
        if fa >= 0:
            out.append(a)
        if (fa >= 0) != (fb >= 0):
            t = fa / (fa - fb)
            out.append((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
    return out


def _area(poly):
    y, z = np.array(poly).T
    return 0.5 * np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z)


def _centroid(poly):
    y, z = np.array(poly).T
    cr = y * np.roll(z, -1) - np.roll(y, -1) * z
    a = 0.5 * cr.sum()
    return (np.sum((y + np.roll(y, -1)) * cr) / (6 * a), np.sum((z + np.roll(z, -1)) * cr) / (6 * a))


@pytest.mark.independent
def test_v_prism_closed_form():
    """Triangular (V) sections: half-breadth y = z tan(a): V = L b T, KB = 2T/3, BM = 2b^2/(3T)."""
    half_angle = np.deg2rad(35.0)
    depth = 12.0
    st = [(x, np.array([0.0, depth * np.tan(half_angle)]), np.array([0.0, depth]))
          for x in (0.0, 50.0)]
    hull = Hull.from_stations(st, depth)
    t = 7.0
    b = t * np.tan(half_angle)
    up = H.upright_particulars(hull, t)
    assert_allclose(up.volume_m3, 50.0 * b * t, rtol=1e-12)
    assert_allclose(up.kb_m, 2 * t / 3, rtol=1e-12)
    assert_allclose(up.bm_m, 2 * b ** 2 / (3 * t), rtol=1e-12)


@pytest.mark.independent
def test_parabolic_waterline_converges():
    """Box sections with parabolic waterlines b(x) = B/2 (1 - (2x/L - 1)^2): V = 2/3 L B T."""
    xs = np.linspace(0, L, 401)
    st = [(x, np.array([0.0, b, b]), np.array([0.0, 0.0, D]))
          for x, b in zip(xs, np.maximum(B / 2 * (1 - (2 * xs / L - 1) ** 2), 1e-9))]
    hull = Hull.from_stations(st, D)
    up = H.upright_particulars(hull, T)
    assert_allclose(up.volume_m3, 2 / 3 * L * B * T, rtol=1e-4)
    assert_allclose(up.i_t_m4, (B ** 3 / 12) * L * 16 / 35, rtol=1e-4)


@pytest.mark.independent
def test_free_trim_equilibrium_moves_lcb_to_lcg(box):
    """Free-trim balance of a box against the closed form: trim tan = 12 T dx / L^2."""
    up = H.upright_particulars(box, T)
    eq = H.balance(box, up.volume_m3, up.lcb_m + 2.0, np.deg2rad([0.0, 10.0, 20.0]))
    it = eq.integrals
    assert eq.converged.all()
    assert_allclose(it.volume, up.volume_m3, rtol=1e-9)
    assert_allclose(it.mom_x / it.volume, up.lcb_m + 2.0, atol=1e-6)
    # LCG forward of LCB: the box trims by the head (negative trim); box: tan = 12*dx/L^2 * ...
    assert (eq.tan_trim < 0).all()
    # box in pure trim: LCB shift = L^2 tan(theta) / (12 T)  (wall-sided, upright)
    # measured 5e-5 off (the BML of the trapezoid rule over 201 stations, above); bound 3 times that
    assert_allclose(eq.tan_trim[0], -2.0 * 12 * T / L ** 2, rtol=1.5e-4)


@pytest.mark.independent
def test_box_in_waves_gm_is_crest_independent(box):
    """Wall-sided box: same GM crest or trough amidships; rise of KB is H^2/(16 T) exactly."""
    up = H.upright_particulars(box, T)
    kg = 7.0
    height = 4.0
    gm = H.gm_in_waves(box, up.volume_m3, up.lcb_m, kg, height, L, np.array([L / 2, 0.0]))
    assert_allclose(gm[0], gm[1], atol=1e-9)
    assert_allclose(gm[0], up.km_m - kg + height ** 2 / (16 * T), atol=1e-6)


@pytest.fixture(scope="module")
def demo():
    return pg.load_ship("demo")


@pytest.mark.regression
def test_flared_hull_loses_gm_on_crest_gains_in_trough(demo):
    st = H.resolve_loading(demo, "full load")
    lam = demo.lpp_m
    gm = H.gm_in_waves(demo.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, lam / 30, lam,
                       np.array([0.5, 0.0]) * lam)
    assert gm[0] < st.gm_m - 0.02        # crest amidships
    assert gm[1] > st.gm_m + 0.2         # trough amidships
    assert st.gm_m == pytest.approx(1.5, abs=0.01)


@pytest.mark.equivalence
def test_gm_in_waves_from_gz_slope_matches_metacentric_formula(demo):
    """On a wave, dGZ/dheel at zero (from balanced heeled positions) equals KB + I/V - KG."""
    st = H.resolve_loading(demo, "full load")
    lam = demo.lpp_m
    zeta = H.wave_profile(demo.hull.x, 8.0, lam, 0.5 * lam)
    c = H.stability_curve(demo.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, np.deg2rad([0.0, 0.25]),
                          zeta)
    gm_slope = c.gz_m[1] / np.sin(c.heel_rad[1])
    gm = H.gm_in_waves(demo.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, 8.0, lam, 0.5 * lam)
    # the secant over 0.25 deg differs from the slope at zero by the GZ curve's curvature: measured
    # 9.4e-5 m; bound 2.5 times that
    assert_allclose(gm_slope, gm, atol=2.5e-4)


@pytest.mark.equivalence
def test_heading_stretches_wave_along_hull():
    x = np.linspace(0, 100, 5)
    z60 = H.wave_profile(x, 2.0, 100.0, 0.0, heading_deg=120.0)   # |cos| = 0.5: 200 m along hull
    z0 = H.wave_profile(x, 2.0, 200.0, 0.0, heading_deg=180.0)
    assert_allclose(z60, z0, atol=1e-12)


@pytest.mark.independent
def test_gz_is_kn_minus_kg_sin(demo):
    """Changing KG does not redo the geometry: GZ tables differ by -dKG sin(heel) only."""
    st = H.resolve_loading(demo, "full load")
    heel = np.deg2rad(np.arange(0, 60, 10.0))
    a = H.stability_curve(demo.hull, st.volume_m3, st.lcg_m, 15.0, heel)
    b = H.stability_curve(demo.hull, st.volume_m3, st.lcg_m, 16.0, heel)
    assert_allclose(a.gz_m - b.gz_m, np.sin(heel), atol=1e-12)


@pytest.mark.regression
def test_resolve_loading_gm_override(demo):
    st = H.resolve_loading(demo, "light load", gm_m=1.0)
    assert st.gm_m == pytest.approx(1.0, abs=1e-12)
    assert st.kg_m == pytest.approx(st.upright.km_m - 1.0 - st.free_surface_correction_m)


@pytest.mark.regression
def test_demo_particulars(demo):
    for ld in demo.loadings:
        st = H.resolve_loading(demo, ld.name)
        cb = st.volume_m3 / (demo.lpp_m * demo.breadth_m * st.upright.draft_m)
        assert 0.55 < cb < 0.66
        assert 1.0 <= st.gm_m <= 2.5


def _shoelace_clipped(y, z, heel, lev):
    """Independent check: clip the polygon (Sutherland-Hodgman) and use the shoelace formula."""
    s, c = np.sin(heel), np.cos(heel)
    xi = -y * c + z * s
    eta = lev - (y * s + z * c)
    pts = []
    n = len(y)
    for k in range(n):
        a, b = k, (k + 1) % n
        if eta[a] >= 0:
            pts.append((xi[a], eta[a]))
        if (eta[a] >= 0) != (eta[b] >= 0):
            t = eta[a] / (eta[a] - eta[b])
            pts.append((xi[a] + t * (xi[b] - xi[a]), 0.0))
    if len(pts) < 3:
        return 0.0, 0.0
    p = np.array(pts)
    cr = p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]
    return 0.5 * cr.sum(), np.sum((p[:, 0] + np.roll(p[:, 0], -1)) * cr) / 6


@pytest.mark.independent
def test_kernel_matches_independent_shoelace_on_demo_hull(demo):
    """Random heels (to 120 deg), levels, trims and wave profiles: volume and KN agree."""
    rng = np.random.default_rng(3)
    hull = demo.hull
    x_ref = hull.x_mid_m
    for _ in range(6):
        heel = rng.uniform(0, np.deg2rad(120))
        level = rng.uniform(4, 20)
        tt = rng.uniform(-0.01, 0.01)
        zeta = H.wave_profile(hull.x, rng.uniform(0, 12), demo.lpp_m, rng.uniform(0, demo.lpp_m))
        it = H.hull_integrals(hull, heel, level, tt, zeta)
        w = H.station_weights(hull.x)
        a_ref = np.zeros(hull.n_stations)
        m_ref = np.zeros(hull.n_stations)
        for i in range(hull.n_stations):
            lev = level + (x_ref - hull.x[i]) * tt + zeta[i]
            a_ref[i], m_ref[i] = _shoelace_clipped(hull.poly_y[i], hull.poly_z[i], heel, lev)
        assert_allclose(float(it.volume), w @ a_ref, rtol=1e-12)
        assert_allclose(float(it.mom_xi), w @ m_ref, rtol=1e-10, atol=1e-6)


@pytest.mark.equivalence
def test_sectional_table_integrates_to_volume(demo):
    tab = sections.sectional_table(demo.hull, [0.0, 10.0], [12.0])
    w = H.station_weights(demo.hull.x)
    up = H.upright_particulars(demo.hull, 12.0, 0.0, demo.lpp_m)
    assert tab.shape == (demo.hull.n_stations, 2, 1, 4)
    assert_allclose(w @ tab[:, 0, 0, 0], up.volume_m3, rtol=1e-12)
    assert_allclose(w @ tab[:, 0, 0, 3], up.waterplane_area_m2, rtol=1e-12)


@pytest.mark.regression
def test_refined_hull_interpolates_between_stations():
    """Interpolating a coarse parabolic-waterline hull to many stations reproduces the coarse
    piecewise-linear hull (its volume, its station shapes); it does not recover the exact volume,
    which the coarse trapezoid rule misses by exactly 1/64 (closed form below)."""
    xs = np.linspace(0, L, 9)
    st = [(x, np.array([0.0, b, b]), np.array([0.0, 0.0, D]))
          for x, b in zip(xs, np.maximum(B / 2 * (1 - (2 * xs / L - 1) ** 2), 1e-9))]
    coarse = Hull.from_stations(st, D, L / 2)
    fine = coarse.refined(161)
    exact = 2 / 3 * L * B * T
    v_coarse = H.upright_particulars(coarse, T).volume_m3
    v_fine = H.upright_particulars(fine, T).volume_m3
    assert fine.n_stations == 161
    # linear interpolation of offsets reproduces the coarse piecewise-linear hull ...
    assert_allclose(v_fine, v_coarse, rtol=1e-9)
    # ... and the station shapes stay those of the input (box sections of the local breadth)
    assert_allclose(fine.half_breadth_at(T)[80], B / 2, rtol=1e-9)
    # trapezoid rule on a parabola over n = 8 intervals: relative error -1/n^2 exactly (the 1e-9
    # floor of the end breadths moves it by ~1e-12)
    assert v_coarse / exact - 1 == pytest.approx(-1 / 64, rel=1e-6)


@pytest.mark.equivalence
def test_gz_wave_table_netcdf_roundtrip_and_regz(tmp_path, demo):
    heel = np.arange(0.0, 41.0, 10.0)
    tab = H.gz_wave_table(demo, "full load", heel, [0.0, 6.0], [0.0, 0.5])
    assert tab.dims == ("heel_deg", "wave_height_m", "crest")
    p = tmp_path / "gz.nc"
    tab.to_netcdf(p)
    import xarray as xr

    back = xr.open_dataarray(p)
    assert_allclose(back.values, tab.values)
    assert back.attrs["kg_eff_m"] == tab.attrs["kg_eff_m"]
    # the same table at another GM, from KN, equals a fresh build at that GM
    direct = H.gz_wave_table(demo, "full load", heel, [0.0, 6.0], [0.0, 0.5], gm_m=1.0)
    assert_allclose(H.regz(tab, 1.0).values, direct.values, atol=1e-9)
    assert_allclose(H.regz(tab, 1.0)["gm_wave_m"].values, direct["gm_wave_m"].values, atol=1e-9)
    # calm-water slice: the slope at zero heel is GM
    calm = tab.sel(wave_height_m=0.0, crest=0.0)
    assert_allclose(float(tab["gm_wave_m"].sel(wave_height_m=0.0, crest=0.0)), tab.attrs["gm_m"],
                    atol=1e-9)
    assert calm.sel(heel_deg=10.0) > 0
