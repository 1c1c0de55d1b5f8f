"""3-DOF heave-pitch-roll model and the forced-heave experiment (polarguide.roll.threedof, its
model set-up polarguide.roll.threedof_model and runs polarguide.roll.threedof_run; the sectional
tables of polarguide.ship.sections).

Figures measured when these tests were written (demo ship of commit cf6ae01, full load,
roll zeta 0.03 unless stated):

* calm water, 200 s: |heave| ~ 1e-14 m, |pitch| ~ 1e-16 rad, roll exactly 0;
* GM 1 m, no damping: heave alone 9.570 s vs 9.570 s closed form; pitch alone (heave held)
  9.166 s vs 9.205 s (rho g V GML; the stiffness about G is higher by rho g Awp (x_F - x_G)^2);
  coupled 9.878 / 8.927 s vs the 2x2 eigenperiods 9.873 / 8.922 s; roll (1 deg) 34.25 s vs
  34.29 s at GM 1 m, 21.68 s vs 21.69 s at GM 2.5 m;
* regular head waves, lambda = Lpp, H = 6 m, GM 2 m: max roll (600..1200 s) 11.5 deg at 4.5 m/s
  (Te / T_phi = 0.44 calm, 0.45 with the mean GM in waves), 0.06 / 0.05 deg at 0 and 9 m/s;
* forced heave 2 m at 2 w_mean (GM 0.5 m, h = 0.23 > 4 zeta): 6.7 deg; at 1.5 and 3 w_mean
  0.26 deg; at GM 1 m h = 0.036 < 4 zeta and no parametric roll;
* numba vs scipy (RK45, rtol 1e-7): max roll within 2e-4 deg, histories within 7e-4 deg;
* forward-speed term of the heave damping (-b33 (z' - U th)), H 8 m head waves, Smith on: numba vs
  scipy heave within 5e-5 m at 4.5 and 7 m/s, max heave 3.14 / 2.75 m and 4.49 / 3.68 m with /
  without it; calm-water heave-pitch decay at 10 m/s (draft 11.75 m, assumed coefficients): modes
  10.2957 / 8.8808 s, rates 0.13376 / 0.13526 s-1, the linear eigenvalues to 0.02 % (without the
  term 10.0650 / 9.0380 s).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import polarguide
import polarguide.hydro.bem
from polarguide.sea import realisation
from polarguide.sea import regular as regular_mod
from polarguide.errors import InputError
from polarguide.roll import kernels3dof
from polarguide.roll import threedof as T
from polarguide.ship import sections
from support.roll_reference3dof import run_3dof_reference

LPP = 262.0
#: Roll damping of the test models, fixed so that the tests do not move with the Ikeda estimate.
ZETA = 0.03


@pytest.fixture(scope="module")
def ship():
    return polarguide.load_ship("demo")


@pytest.fixture(scope="module")
def undamped(ship):
    return T.build_model(ship, "full load", 1.0, heave_zeta=0.0, pitch_zeta=0.0, roll_zeta=0.0)


@pytest.fixture(scope="module")
def gm1(ship):
    return T.build_model(ship, "full load", 1.0, roll_zeta=ZETA)


@pytest.fixture(scope="module")
def gm2(ship):
    return T.build_model(ship, "full load", 2.0, roll_zeta=ZETA)


def _mean_period(t, y):
    """Mean spacing of up-crossings of the mean level (linear interpolation). [s]"""
    y = y - np.mean(y)
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    assert tc.size >= 4
    return float(np.mean(np.diff(tc)))


def _spectral_peaks(t, y, n=2):
    dt = t[1] - t[0]
    n_fft = 16 * y.size
    f = np.fft.rfftfreq(n_fft, dt)
    a = np.abs(np.fft.rfft(y - y.mean(), n_fft))
    inner = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    top = inner[np.argsort(a[inner])[::-1][:n]]
    return np.sort(1.0 / f[top])


def _head_wave(height, speed, heading=math.pi, length=LPP):
    rw = regular_mod.regular_wave(height, speed, heading, length_m=length)
    return rw, dict(wave_amplitude=height / 2, wave_number_along=rw.k * math.cos(heading),
                    omega_e=rw.omega_e_signed)


# ---------------------------------------------------------------------------------------------
# set-up and equilibrium


@pytest.mark.regression
def test_tables_symmetry_and_extent(ship):
    tab = sections.section_tables(ship.hull)
    assert tab.table.shape[0] == ship.hull.n_stations
    assert tab.heel_axis_rad[-1] == pytest.approx(math.pi)
    assert np.all(tab.table[:, 0, :, 1] == 0.0)
    # the level axis reaches past every section at every heel: constant at both ends
    assert np.all(tab.table[:, :, 0, 0] == 0.0)
    np.testing.assert_allclose(tab.table[:, :, -1, 0], tab.table[:, :, -2, 0], rtol=0, atol=1e-9)
    assert sections.section_tables(ship.hull) is tab  # cached per hull
    with pytest.raises(ValueError):
        tab.table[0, 0, 0, 0] = 1.0


@pytest.mark.regression
def test_model_rest_state_and_masses(ship, gm1):
    st = polarguide.ship.hydrostatics.resolve_loading(ship, "full load", 1.0)
    assert gm1.level0_m == st.upright.draft_m
    assert abs(gm1.table_volume_error) < 1e-3
    assert gm1.x_g_m == pytest.approx(st.lcg_m, abs=0.05)
    assert gm1.gm_m == pytest.approx(1.0)
    # BEM added masses (the shipped cache): same order as the displacement and pitch inertia
    assert 0.5 < gm1.a33_kg / gm1.mass_kg < 2.0
    assert 0.5 < gm1.a55_kg_m2 / gm1.i55_kg_m2 < 2.0
    assert "BEM" in gm1.damping_source
    # A44 is taken at the natural roll frequency it gives: omega^2 (I44 + A44(omega)) = C44
    rc = polarguide.hydro.bem.cached_coefficients(ship, "full load")
    om = gm1.roll_omega_rad_s
    assert gm1.a44_kg_m2 == pytest.approx(rc.added_mass("roll", "roll", om, kg_m=gm1.kg_m),
                                          rel=1e-5)
    assert 0.05 < gm1.a44_kg_m2 / gm1.i44_kg_m2 < 0.4
    # heave: A33 and B33 at the heave natural frequency omega^2 (m + A33(omega)) = C33
    om3 = 2 * math.pi / gm1.heave_period_s
    assert gm1.a33_kg == pytest.approx(rc.added_mass("heave", "heave", om3), rel=1e-5)
    assert gm1.b33 == pytest.approx(rc.damping("heave", "heave", om3), rel=1e-4)
    # without coefficients: the assumed values (20 % added inertia, half-circle strips)
    old = T.build_model(ship, "full load", 1.0, roll_zeta=ZETA, radiation=None)
    assert old.a44_kg_m2 == pytest.approx(T.ADDED_ROLL_INERTIA_FRACTION * old.i44_kg_m2)
    assert old.b33 == pytest.approx(2 * T.HEAVE_DAMPING_RATIO * math.sqrt(
        old.c33_n_m * (old.mass_kg + old.a33_kg)))
    assert 0 < gm1.capsize_angle_rad <= math.pi / 2
    assert gm1.b1 == pytest.approx(2 * ZETA * math.sqrt(gm1.c44_nm_rad * (gm1.i44_kg_m2
                                                                          + gm1.a44_kg_m2)))


@pytest.mark.equivalence
def test_default_roll_damping_is_the_damping_module(ship):
    """Without damping arguments the roll damping and added inertia are those of the 1.5-DOF
    path (polarguide.hydro.damping: the demo ship has no [damping], so simplified Ikeda)."""
    from polarguide.hydro import damping as D
    model = T.build_model(ship, "full load", 1.5, speed_m_s=5.0)
    st = polarguide.ship.hydrostatics.resolve_loading(ship, "full load", 1.5)
    up = st.upright
    d = D.ship_roll_damping(
        ship, mass_kg=model.mass_kg, kxx_m=ship.loading("full load").kxx_m, draft_m=up.draft_m,
        cb=st.volume_m3 / (ship.lpp_m * ship.breadth_m * up.draft_m),
        cm=sections.midship_coefficient(ship.hull, ship.lpp_m, ship.breadth_m, up.draft_m),
        gm_m=st.gm_m, kg_m=st.kg_m, speed_m_s=5.0, a44_kgm2=model.a44_kg_m2,
        wave_b44_nms=polarguide.hydro.bem.ship_roll_radiation(
            ship, "full load", model.mass_kg, ship.loading("full load").kxx_m, st.gm_m,
            st.kg_m).b44_nms)
    assert (model.b1, model.b2, model.b3) == (d.b1_nms, d.b2_nms2, d.b3_nms3)
    assert model.damping_source.startswith(d.source)
    assert "wave part from the BEM" in d.source
    assert model.a44_kg_m2 == pytest.approx(d.a44_kgm2)


@pytest.mark.regression
@pytest.mark.parametrize("trim_m", [0.0, 2.0])
def test_calm_water_equilibrium_no_drift(ship, trim_m):
    ld = dataclasses.replace(ship.loading("full load"), trim_m=trim_m, draft_m=11.7)
    trimmed = dataclasses.replace(ship, loadings=(ld,))
    model = T.build_model(trimmed, "full load", 1.2, tables=sections.section_tables(ship.hull))
    res = T.run_3dof(model, dt=0.1, duration=200.0, roll_0=0.0, record=[0])
    assert np.nanmax(np.abs(res.heave_history)) < 1e-9
    assert np.nanmax(np.abs(res.pitch_history)) < 1e-11
    assert np.all(res.history == 0.0)
    assert not res.capsized[0]


# ---------------------------------------------------------------------------------------------
# natural periods


@pytest.mark.independent
def test_heave_period_matches_c33(undamped):
    res = T.run_3dof(undamped, dt=0.05, duration=200.0, heave_0=0.2, roll_0=0.0,
                     pitch_fixed=True, record=[0])
    period = _mean_period(res.history_time[0], res.heave_history[0])
    closed = 2 * math.pi * math.sqrt((undamped.mass_kg + undamped.a33_kg) / undamped.c33_n_m)
    assert period == pytest.approx(closed, rel=0.01)


@pytest.mark.independent
def test_pitch_period_matches_c55(undamped):
    # heave held (prescribed with zero amplitude): pitch alone about G
    res = T.run_3dof(undamped, dt=0.05, duration=200.0, forced_heave_amplitude=0.0,
                     forced_heave_omega=0.0, pitch_0=0.002, roll_0=0.0, record=[0])
    period = _mean_period(res.history_time[0], res.pitch_history[0])
    closed = 2 * math.pi * math.sqrt((undamped.i55_kg_m2 + undamped.a55_kg_m2)
                                     / undamped.c55_nm_rad)
    assert period == pytest.approx(closed, rel=0.02)


@pytest.mark.independent
def test_coupled_heave_pitch_periods(undamped):
    res = T.run_3dof(undamped, dt=0.05, duration=400.0, heave_0=0.2, pitch_0=0.001, roll_0=0.0,
                     record=[0])
    peaks = _spectral_peaks(res.history_time[0], res.pitch_history[0])
    expected = np.sort(undamped.coupled_heave_pitch_periods())
    np.testing.assert_allclose(peaks, expected, rtol=0.01)


@pytest.mark.independent
@pytest.mark.parametrize("gm_m", [1.0, 2.5])
def test_roll_period_matches_gm(ship, gm_m):
    model = T.build_model(ship, "full load", gm_m, heave_zeta=0.0, pitch_zeta=0.0,
                          roll_zeta=0.0)
    res = T.run_3dof(model, dt=0.1, duration=12 * model.roll_period_s,
                     roll_0=math.radians(1.0), record=[0])
    period = _mean_period(res.history_time[0], res.history[0])
    closed = 2 * math.pi * math.sqrt((model.i44_kg_m2 + model.a44_kg_m2)
                                     / (model.rho_kg_m3 * 9.80665 * model.volume_m3 * gm_m))
    assert model.roll_period_s == pytest.approx(closed)
    assert period == pytest.approx(closed, rel=0.015)


# ---------------------------------------------------------------------------------------------
# parametric roll


@pytest.mark.regression
def test_parametric_roll_in_head_seas_near_half_roll_period(ship, gm2):
    """lambda = Lpp, H = 6 m, GM 2 m: roll builds up only where Te is close to T_phi / 2.

    With this flared hull the mean GM in waves exceeds the calm-water GM (methods-reference
    section 12), and the nonlinear (hardening) GZ bends the tongue: the band with roll lies at
    Te / T_phi ~ 0.41..0.48 of the in-wave roll period, slightly below 1/2. (With the BEM heave
    and pitch coefficients the band reaches Te 9.45 s, 7.5 m/s; the fast case is 11 m/s.)
    """
    speeds = np.array([0.0, 4.5, 11.0])
    cases = [_head_wave(6.0, u) for u in speeds]
    kw = {k: [c[1][k] for c in cases] for k in cases[0][1]}
    res = T.run_3dof(gm2, dt=0.1, duration=1200.0, skip=600.0, ramp=30.0, **kw)
    st = polarguide.ship.hydrostatics.resolve_loading(ship, "full load", 2.0)
    gm_wave = polarguide.ship.hydrostatics.gm_in_waves(
        ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, 6.0, LPP,
        np.linspace(0, LPP, 20, endpoint=False)).mean()
    t_phi_wave = gm2.roll_period_s * math.sqrt(2.0 / gm_wave)
    ratio = np.array([c[0].encounter_period_s for c in cases]) / t_phi_wave
    roll = np.degrees(res.max_roll)
    assert roll[1] > 5.0 and abs(ratio[1] - 0.5) < 0.1
    assert roll[0] < 1.0 and ratio[0] > 0.54      # too slow: Te well above T_phi / 2
    assert roll[2] < 1.0 and ratio[2] < 0.40      # too fast
    assert not res.capsized.any()


@pytest.mark.regression
@pytest.mark.slow
def test_parametric_roll_in_following_seas(ship):
    model = T.build_model(ship, "full load", 1.5, roll_zeta=ZETA)
    speeds = np.array([0.5, 5.0])
    cases = [_head_wave(6.0, u, heading=0.0) for u in speeds]
    kw = {k: [c[1][k] for c in cases] for k in cases[0][1]}
    res = T.run_3dof(model, dt=0.1, duration=1200.0, skip=600.0, ramp=30.0, **kw)
    ratio = np.array([c[0].encounter_period_s for c in cases]) / model.roll_period_s
    roll = np.degrees(res.max_roll)
    assert roll[0] > 5.0 and abs(ratio[0] - 0.5) < 0.05
    assert roll[1] < 1.0 and ratio[1] > 0.6


@pytest.mark.regression
@pytest.mark.slow
def test_quasi_static_limit_agrees_with_15dof(ship):
    """With heave and pitch made quasi-static (inertia cut to 2 %, damped), the 3-DOF model
    reproduces the 1.5-DOF model on the same hydrostatics: head seas, lambda = Lpp, H = 6 m,
    GM 2 m, the same (Ikeda) roll damping; max roll over 600..1200 s within 2 deg.

    (With the real heave/pitch inertia the head-sea band moves to higher speed: Te ~ 10-11 s lies
    near the heave and pitch periods, so the draft and trim respond dynamically.)"""
    from polarguide.roll import simulate as S
    from polarguide.constants import KNOT

    model = T.build_model(ship, "full load", 2.0)
    f = 0.02
    m33, m55 = f * model.mass_kg, f * model.i55_kg_m2
    quasi = dataclasses.replace(
        model, a33_kg=m33 - model.mass_kg, a55_kg_m2=m55 - model.i55_kg_m2,
        b33=1.4 * math.sqrt(model.c33_n_m * m33), b55=1.4 * math.sqrt(model.c55_nm_rad * m55))
    speeds = [2.0, 3.0, 6.0]
    cases = [_head_wave(6.0, u) for u in speeds]
    kw = {k: [c[1][k] for c in cases] for k in cases[0][1]}
    res = T.run_3dof(quasi, dt=0.02, duration=1200.0, skip=600.0, ramp=30.0, **kw)
    for u, roll3 in zip(speeds, np.degrees(res.max_roll)):
        out = S.simulate_regular(ship, "full load", 2.0, 6.0, u / KNOT, 180.0,
                                 wave_length_m=LPP, duration_s=1200.0)
        t = out["time_s"]
        roll15 = float(np.nanmax(np.abs(out["roll_deg"][t >= 600.0])))
        assert abs(roll3 - roll15) < 2.0, (u, roll3, roll15)


@pytest.fixture(scope="module")
def gm05(ship):
    return T.build_model(ship, "full load", 0.5, roll_zeta=ZETA)


def _zeta(model):
    return model.b1 / (2 * math.sqrt(model.c44_nm_rad * (model.i44_kg_m2 + model.a44_kg_m2)))


@pytest.mark.regression
def test_forced_heave_excites_parametric_roll_only_at_twice_roll_frequency(gm05):
    """GM 0.5 m, heave 2 m: the roll stiffness varies by h > 4 zeta over the cycle.

    The tuning is to the mean stiffness over the heave cycle (it rises with the amplitude, the
    stiffness being curved in the draft), from :func:`forced_heave_mathieu`.
    """
    mp = T.forced_heave_mathieu(gm05, 2.0)
    assert abs(mp.h) > 4 * _zeta(gm05)
    ratios = np.array([1.5, 2.0, 3.0])
    res = T.run_3dof(gm05, dt=0.1, duration=1500.0, skip=750.0,
                     forced_heave_amplitude=2.0, forced_heave_omega=ratios * mp.omega_mean_rad_s,
                     pitch_fixed=True)
    roll = np.degrees(res.max_roll)
    assert roll[1] > 4.0
    assert roll[0] < 1.0 and roll[2] < 1.0
    np.testing.assert_allclose(res.max_heave, 2.0, rtol=1e-6)
    # no heave, no GM variation, no parametric growth: the same run just decays
    calm = T.run_3dof(gm05, dt=0.1, duration=1500.0, skip=750.0, forced_heave_amplitude=0.0,
                      forced_heave_omega=2.0 * mp.omega_mean_rad_s, pitch_fixed=True)
    assert np.degrees(calm.max_roll[0]) < 1.0


@pytest.mark.regression
def test_forced_heave_below_mathieu_threshold_stays_upright(gm1):
    """At GM 1 m the volume and KM changes nearly cancel: h < 4 zeta and no parametric roll."""
    mp = T.forced_heave_mathieu(gm1, 2.0)
    assert abs(mp.h) < 4 * _zeta(gm1)
    res = T.run_3dof(gm1, dt=0.1, duration=1500.0, skip=750.0, forced_heave_amplitude=2.0,
                     forced_heave_omega=2.0 * mp.omega_mean_rad_s, pitch_fixed=True)
    assert np.degrees(res.max_roll[0]) < 1.0


@pytest.mark.regression
def test_simulate_forced_heave_front_end(ship, gm05):
    om = 2.1 * T.forced_heave_mathieu(gm05, 2.0).omega_mean_rad_s
    out = T.simulate_forced_heave(ship, "full load", 0.5, amplitude_m=2.0, omega_rad_s=om,
                                  duration_s=1200.0, dt_s=0.1,
                                  model_kwargs={"roll_zeta": ZETA})
    for key in ("time_s", "roll_rad", "heave_m", "pitch_rad", "max_roll_rad", "capsized",
                "time_to_capsize_s", "natural_roll_period_s", "encounter_period_s"):
        assert key in out
    assert out["time_s"].shape == out["roll_rad"].shape == out["heave_m"].shape
    np.testing.assert_allclose(out["heave_m"], 2.0 * np.cos(om * out["time_s"]), atol=1e-12)
    assert np.all(out["pitch_rad"] == 0.0)
    assert math.degrees(out["max_roll_rad"]) > 7.0
    assert out["capsized"] is False and out["time_to_capsize_s"] is None
    assert out["natural_roll_period_s"] == pytest.approx(gm05.roll_period_s)
    assert out["encounter_period_s"] == pytest.approx(2 * math.pi / om)


@pytest.mark.regression
def test_simulate_3dof_front_end_regular_and_calm(ship):
    out = T.simulate_3dof(ship, "full load", 2.0, wave_height_m=6.0, wave_length_m=LPP,
                          speed_m_s=4.5, heading_rad=math.pi, duration_s=300.0, dt_s=0.1)
    assert "Ikeda" in out["damping_source"] or "ship file" in out["damping_source"]
    assert out["encounter_period_s"] == pytest.approx(
        regular_mod.regular_wave(6.0, 4.5, math.pi, length_m=LPP).encounter_period_s)
    assert out["time_s"][-1] == pytest.approx(300.0)
    assert 0.5 < out["max_heave_m"] < 6.0
    calm = T.simulate_3dof(ship, "full load", 2.0, duration_s=100.0, dt_s=0.1)
    assert calm["encounter_period_s"] is None
    assert calm["max_roll_rad"] == pytest.approx(math.radians(5.0))


@pytest.mark.regression
def test_simulate_3dof_irregular_sea_runs(ship):
    out = T.simulate_3dof(ship, "full load", 2.0, hs_m=5.0, tp_s=12.0, seed=3, speed_m_s=5.0,
                          heading_rad=math.pi, duration_s=200.0, dt_s=0.1)
    assert np.all(np.isfinite(out["roll_rad"]))
    assert 0.3 < np.std(out["heave_m"][500:]) < 3.0


# ---------------------------------------------------------------------------------------------
# numerics


@pytest.mark.independent
def test_numba_matches_scipy_reference(gm05, gm2):
    _, wave = _head_wave(6.0, 4.5)
    kw = dict(dt=0.1, duration=450.0, ramp=30.0, record=[0], roll_0=math.radians(8.0))
    cases = [
        (gm2, dict(**wave)),
        (gm05, dict(forced_heave_amplitude=2.0, pitch_fixed=True,
                    forced_heave_omega=2.1 * T.forced_heave_mathieu(gm05, 2.0).omega_mean_rad_s)),
    ]
    worst = 0.0
    for model, extra in cases:
        a = T.run_3dof(model, **kw, **extra)
        b = run_3dof_reference(model, **kw, **extra)
        diff = np.degrees(abs(a.max_roll[0] - b.max_roll[0]))
        hist = np.degrees(np.nanmax(np.abs(a.history - b.history)))
        worst = max(worst, diff, hist)
        assert np.nanmax(np.abs(a.heave_history - b.heave_history)) < 1e-3
    assert worst < 0.5


@pytest.mark.independent
@pytest.mark.slow
def test_numba_matches_scipy_reference_long_and_irregular(ship, gm05, gm2):
    real = realisation.irregular_sea(6.0, 12.0, 5.0, math.pi, 600.0, 0.1, seed=7)
    elev = T.station_elevation(real, gm2.tables)
    runs = [
        (gm2, dict(elevation=elev, elevation_dt=0.1, duration=600.0)),
        (gm05, dict(forced_heave_amplitude=2.0, pitch_fixed=True, duration=1200.0,
                    forced_heave_omega=2.0 * T.forced_heave_mathieu(gm05, 2.0).omega_mean_rad_s)),
        (T.build_model(ship, "full load", 1.5, roll_zeta=ZETA),
         dict(**_head_wave(6.0, 0.5, heading=0.0)[1], duration=1200.0, ramp=30.0)),
    ]
    for model, extra in runs:
        a = T.run_3dof(model, dt=0.1, record=[0], **extra)
        b = run_3dof_reference(model, dt=0.1, record=[0], **extra)
        assert np.degrees(abs(a.max_roll[0] - b.max_roll[0])) < 0.5


@pytest.mark.equivalence
def test_serial_equals_parallel_and_time_step_convergence(gm2):
    _, wave = _head_wave(6.0, 4.5)
    kw = dict(duration=600.0, ramp=30.0, roll_0=[math.radians(5.0), math.radians(-3.0)], **wave)
    a = T.run_3dof(gm2, dt=0.1, parallel=True, **kw)
    b = T.run_3dof(gm2, dt=0.1, parallel=False, **kw)
    assert np.array_equal(a.max_roll, b.max_roll) and np.array_equal(a.max_heave, b.max_heave)
    c = T.run_3dof(gm2, dt=0.05, **kw)
    np.testing.assert_allclose(np.degrees(c.max_roll), np.degrees(a.max_roll), atol=0.05)


@pytest.mark.regression
def test_port_starboard_symmetry(gm2):
    _, wave = _head_wave(6.0, 4.5)
    res = T.run_3dof(gm2, dt=0.1, duration=600.0, ramp=30.0,
                     roll_0=[math.radians(5.0), math.radians(-5.0)], record=[0, 1], **wave)
    np.testing.assert_allclose(res.history[0], -res.history[1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.heave_history[0], res.heave_history[1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.pitch_history[0], res.pitch_history[1], rtol=0, atol=1e-14)
    assert res.max_roll[0] == pytest.approx(res.max_roll[1], abs=1e-12)


# ---------------------------------------------------------------------------------------------
# capsize


@pytest.mark.independent
def test_capsize_with_negative_gm_reports_a_time(ship):
    with pytest.warns(polarguide.errors.StabilityWarning):
        model = T.build_model(ship, "full load", -3.0)
    assert model.capsize_angle_rad == pytest.approx(math.pi / 2)
    res = T.run_3dof(model, dt=0.1, duration=300.0, record=[0])
    assert res.capsized[0]
    t_cap = res.time_to_capsize[0]
    assert 5.0 < t_cap < 300.0
    n_valid = np.count_nonzero(np.isfinite(res.history[0]))
    assert res.history_time[0, n_valid - 1] == pytest.approx(t_cap, abs=0.1 + 1e-9)
    assert np.all(np.isnan(res.history[0, n_valid:]))
    ref = run_3dof_reference(model, dt=0.1, duration=300.0)
    assert ref.capsized[0] and ref.time_to_capsize[0] == pytest.approx(t_cap, abs=0.5)


@pytest.mark.equivalence
def test_capsize_angle_stops_parametric_roll(gm05):
    om = 2.1 * T.forced_heave_mathieu(gm05, 2.0).omega_mean_rad_s
    kw = dict(dt=0.1, duration=1200.0, forced_heave_amplitude=2.0, forced_heave_omega=om,
              pitch_fixed=True, record=[0])
    free = T.run_3dof(gm05, **kw)
    cap = math.radians(7.0)
    stopped = T.run_3dof(gm05, capsize_angle=cap, **kw)
    assert not free.capsized[0] and stopped.capsized[0]
    phi = np.abs(free.history[0])
    k = int(np.argmax(phi > cap))
    expected = free.history_time[0, k - 1] + 0.1 * (cap - phi[k - 1]) / (phi[k] - phi[k - 1])
    assert stopped.time_to_capsize[0] == pytest.approx(expected, abs=1e-9)
    assert np.all(np.isnan(stopped.history[0, k + 1:]))


# ---------------------------------------------------------------------------------------------
# input checks


@pytest.mark.regression
def test_bad_input_is_reported(ship, gm1):
    with pytest.raises(InputError):
        T.run_3dof(gm1, dt=0.0, duration=10.0)
    with pytest.raises(InputError):
        T.run_3dof(gm1, dt=0.1, duration=10.0, forced_heave_amplitude=1.0)
    with pytest.raises(InputError):
        T.run_3dof(gm1, dt=0.1, duration=10.0, wave_amplitude=1.0,
                   elevation=np.zeros((101, ship.hull.n_stations)))
    with pytest.raises(InputError):  # series too short for the run
        T.run_3dof(gm1, dt=0.1, duration=10.0, elevation=np.zeros((50, ship.hull.n_stations)))
    with pytest.raises(InputError):
        T.run_3dof(gm1, dt=0.1, duration=10.0, elevation=np.zeros((101, 3)))
    with pytest.raises(InputError):
        T.run_3dof([gm1, gm1, gm1], dt=[0.1, 0.1], duration=10.0)
    with pytest.raises(InputError):
        T.build_model(ship, "full load", 1.0, roll_zeta=0.03, b1=1e8)
    with pytest.raises(InputError):
        T.build_model(ship, "no such loading")


@pytest.mark.equivalence
def test_run_irregular_cube_call_pattern_equals_run_3dof(ship):
    """The cube's call pattern (models per loading, per-case RollParameters) gives the same runs as
    models built at each case's GM with the same inertia and damping."""
    from polarguide.roll import simulate as S
    lm = S.loading_model(ship, "full load")
    # heave and pitch coefficients at one frequency, so that they do not move with GM
    base = T.build_model(ship, "full load", 1.5, radiation_omega_rad_s=0.7)
    params = [S.roll_parameters(ship, lm, gm, u) for gm, u in ((2.0, 0.0), (1.2, 3.0))]
    real = realisation.irregular_sea_batch([9.0, 9.0], [13.0, 13.0], [0.0, 3.0], [math.pi, math.pi],
                                     [1, 2], 300.0, 0.25)
    elev = T.station_elevation(real, base.tables)
    res = T.run_irregular([base], params, [0, 0], elev, 300.0, 0.25, record=[0, 1])
    for c, p in enumerate(params):
        m = T.build_model(ship, "full load", p.gm_m, b1=p.b1, b2=p.b2, b3=p.b3,
                          a44_kg_m2=p.inertia_kg_m2 - base.i44_kg_m2, radiation_omega_rad_s=0.7)
        ref = T.run_3dof(m, dt=0.25, duration=300.0, elevation=elev[c], elevation_dt=0.25,
                         roll_0=math.radians(1.0), capsize_angle=p.capsize_angle_rad, record=[0])
        np.testing.assert_allclose(res.history[c], ref.history[0], rtol=1e-9, atol=1e-12)
        assert res.max_roll[c] == pytest.approx(ref.max_roll[0], rel=1e-9)
    with pytest.raises(InputError, match="table_index"):
        T.run_irregular([base], params, [0, 1], elev, 300.0, 0.25)


# ---------------------------------------------------------------------------------------------
# Smith correction of the heave force and pitch moment


@pytest.mark.independent
def test_smith_factor_of_a_box_and_its_heave_force(box_ship_dir):
    """Wall-sided box: kappa = exp(-k T) exactly, and the heave force on a regular wave is the
    linear Froude-Krylov force rho g B exp(-k T) a int_0^L cos(k x - w t) dx (closed form)."""
    from support.roll_reference3dof import loads
    from polarguide.ship.model import load_ship

    from conftest import box_offsets

    (box_ship_dir / "box.csv").write_text(box_offsets(n=201))
    model = T.build_model(load_ship(box_ship_dir / "box.toml"), "even", roll_zeta=0.05)
    k = 2 * math.pi / 150.0
    np.testing.assert_allclose(model.smith_factors(k)[1:-1], math.exp(-k * 6.0), rtol=1e-12)
    a, we, t = 0.5, 0.7, 3.0
    args = T.prepare_3dof(model, dt=0.1, duration=1.0, wave_amplitude=a, wave_number_along=-k,
                          omega_e=we, smith=True)
    f3, m5, _ = loads(args, 0, t, 0.0, 0.0, 0.0)
    # zeta = a cos(-k x - we t) along x in [0, L]
    from polarguide.constants import G

    exact = (1025.0 * G * 20.0 * math.exp(-k * 6.0) * a
             * (math.sin(-k * 100.0 - we * t) - math.sin(-we * t)) / -k)
    assert f3 == pytest.approx(exact, rel=1e-4)  # trapezoid stations, h = 0.5 m
    plain = T.prepare_3dof(model, dt=0.1, duration=1.0, wave_amplitude=a, wave_number_along=-k,
                           omega_e=we)
    f3_plain, _, _ = loads(plain, 0, t, 0.0, 0.0, 0.0)
    assert f3_plain == pytest.approx(exact / math.exp(-k * 6.0), rel=1e-4)
    with pytest.raises(InputError, match="wave_number"):
        T.prepare_3dof(model, dt=0.1, duration=1.0, elevation=np.zeros((11, model.tables.x_m.size)),
                       smith=True)


@pytest.mark.independent
def test_smith_numba_equals_scipy_and_reduces_heave_and_pitch(gm2):
    rw, kw = _head_wave(8.0, 3.0)
    run = dict(dt=0.1, duration=300.0, **kw)
    plain = T.run_3dof(gm2, **run)
    smith = T.run_3dof(gm2, smith=True, **run)
    from support.roll_reference3dof import run_3dof_reference

    ref = run_3dof_reference(gm2, smith=True, **run)
    assert smith.max_roll[0] == pytest.approx(ref.max_roll[0], rel=1e-4)
    assert smith.max_heave[0] == pytest.approx(ref.max_heave[0], rel=1e-4)
    # kappa 0.75-0.99 along the demo hull at lambda = Lpp: less heave and pitch
    assert smith.max_heave[0] < 0.95 * plain.max_heave[0]
    assert smith.max_pitch[0] < 0.95 * plain.max_pitch[0]


# ---------------------------------------------------------------------------------------------
# forward-speed term of the heave damping: -b33 (z' - U th)


def _speed_cases(speeds, height=8.0):
    """Head waves of length Lpp at these speeds, as per-case run_3dof arguments."""
    cases = [_head_wave(height, u) for u in speeds]
    return {k: [c[1][k] for c in cases] for k in cases[0][1]}


@pytest.mark.independent
def test_speed_term_numba_equals_scipy_reference(gm2):
    """Kernel and scipy reference with the term (pitch free, Smith on, H 8 m head waves at 4.5
    and 7 m/s): histories agree to 1e-3 m / 1e-5 rad / 0.01 deg, while the term itself moves
    the heave by 0.4-0.8 m (max heave 3.14 vs 2.75 m at 4.5 m/s, 4.49 vs 3.68 m at 7 m/s)."""
    speeds = [4.5, 7.0]
    run = dict(dt=0.1, duration=300.0, ramp=30.0, record=[0, 1], roll_0=math.radians(8.0),
               smith=True, speed=speeds, **_speed_cases(speeds))
    a = T.run_3dof(gm2, **run)
    b = run_3dof_reference(gm2, **run)
    off = T.run_3dof(gm2, speed_coupling=False, **run)
    assert np.nanmax(np.abs(a.heave_history - b.heave_history)) < 1e-3
    assert np.nanmax(np.abs(a.pitch_history - b.pitch_history)) < 1e-5
    assert np.degrees(np.nanmax(np.abs(a.history - b.history))) < 0.01
    np.testing.assert_allclose(a.max_heave, b.max_heave, rtol=1e-4)
    np.testing.assert_allclose(a.max_roll, b.max_roll, rtol=1e-4)
    moved = np.nanmax(np.abs(a.heave_history - off.heave_history), axis=1)
    assert np.all(moved > 0.1), moved
    assert np.all(a.max_heave > 1.1 * off.max_heave)  # the term raises heave in head seas


@pytest.mark.equivalence
def test_speed_term_at_zero_speed_changes_nothing_bit_for_bit(ship, gm2):
    """U = 0 (the model's default speed or given) leaves every history bit-for-bit that of the
    run without the term, with pitch free in a wave; the same pair at 4.5 m/s differs, so the
    equality is not vacuous. The params column holds the speed only when the term is on."""
    wave = _speed_cases([4.5], height=6.0)
    run = dict(dt=0.1, duration=300.0, ramp=30.0, record=[0], smith=True, **wave)
    assert gm2.speed_m_s == 0.0
    base = T.run_3dof(gm2, speed_coupling=False, **run)
    for extra in ({}, {"speed": 0.0}, {"speed": 0.0, "speed_coupling": True}):
        res = T.run_3dof(gm2, **run, **extra)
        for h in ("history", "heave_history", "pitch_history"):
            assert np.array_equal(getattr(res, h), getattr(base, h), equal_nan=True), (extra, h)
        assert np.array_equal(res.max_heave, base.max_heave)
    moving = T.run_3dof(gm2, speed=4.5, **run)
    assert not np.array_equal(moving.heave_history, base.heave_history, equal_nan=True)
    assert T.run_3dof(gm2, speed=4.5, speed_coupling=False, **run).max_heave[0] \
        == base.max_heave[0]
    # the column: model speed by default, per-case override, zero when off
    fast = T.build_model(ship, "full load", 2.0, roll_zeta=ZETA, speed_m_s=4.5)
    assert fast.speed_m_s == 4.5
    p = T.prepare_3dof([gm2, fast], dt=0.1, duration=1.0)["params"]
    np.testing.assert_array_equal(p[:, kernels3dof.P_SPEED], [0.0, 4.5])
    p = T.prepare_3dof(fast, dt=0.1, duration=1.0, speed=[1.0, 2.0],
                       speed_coupling=[True, False])["params"]
    np.testing.assert_array_equal(p[:, kernels3dof.P_SPEED], [1.0, 0.0])
    # the front end at 0 m/s: on and off identical
    kw = dict(wave_height_m=6.0, wave_length_m=LPP, speed_m_s=0.0, duration_s=200.0)
    on = T.simulate_3dof(ship, "full load", 2.0, **kw)
    no = T.simulate_3dof(ship, "full load", 2.0, speed_coupling=False, **kw)
    assert on["speed_coupling"] is True and no["speed_coupling"] is False
    for key in ("heave_m", "pitch_rad", "roll_rad"):
        assert np.array_equal(on[key], no[key])


def _identified_modes(z, th, dt):
    """Complex eigenvalues (Im > 0, by frequency) of the free response z(t), th(t): the 4x4
    transition of the state (z_n, th_n, z_n-1, th_n-1) fitted by least squares. [s-1]"""
    s = np.vstack([z[1:], th[1:], z[:-1], th[:-1]])
    mu = np.linalg.eigvals(s[:, 1:] @ np.linalg.pinv(s[:, :-1]))
    lam = np.log(mu.astype(complex)) / dt
    lam = lam[lam.imag > 0]
    return lam[np.argsort(lam.imag)]


def _linear_modes(model, speed):
    """Eigenvalues of det(M s^2 + B s + C) = 0 about G, masses and damping diagonal, the
    stiffness of coupled_heave_pitch_periods with -b33 U added in the heave row, pitch column."""
    m = np.diag([model.mass_kg + model.a33_kg, model.i55_kg_m2 + model.a55_kg_m2])
    b = np.diag([model.b33, model.b55])
    c = np.array([[model.c33_n_m, model.c35_n - model.b33 * speed],
                  [model.c35_n, model.c55_nm_rad + model.c35_n ** 2 / model.c33_n_m]])
    a = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(m, c), -np.linalg.solve(m, b)]])
    lam = np.linalg.eigvals(a)
    lam = lam[lam.imag > 0]
    return lam[np.argsort(lam.imag)]


@pytest.mark.independent
def test_speed_term_free_heave_pitch_decay_matches_linear_eigenvalues(ship):
    """Calm water, 10 m/s, heave released from 5 cm: the decay's two modes (identified from the
    histories) have the periods and decay rates of the linear 2x2 system with the extra
    stiffness -b33 U, within 0.1 % and 0.5 %. Rest draft 11.75 m, mid-cell of the 0.5 m level
    axis, so the tables are linear over the motion (measured: 10.2957 / 8.8808 s, rates
    0.13376 / 0.13526 s-1, all within 0.02 %). Without the term the periods are
    10.0650 / 9.0380 s: 2.2 % and 1.7 % away, outside the tolerance."""
    speed = 10.0
    ld = dataclasses.replace(ship.loading("full load"), draft_m=11.75)
    model = T.build_model(dataclasses.replace(ship, loadings=(ld,)), "full load", 1.0,
                          roll_zeta=ZETA, radiation=None, speed_m_s=speed,
                          tables=sections.section_tables(ship.hull))
    dt = 0.05
    for coupling, u_lin in ((True, speed), (False, 0.0)):
        res = T.run_3dof(model, dt=dt, duration=60.0, heave_0=0.05, roll_0=0.0, record=[0],
                         speed_coupling=coupling)
        sim = _identified_modes(res.heave_history[0], res.pitch_history[0], dt)
        lin = _linear_modes(model, u_lin)
        np.testing.assert_allclose(2 * np.pi / sim.imag, 2 * np.pi / lin.imag, rtol=1e-3)
        np.testing.assert_allclose(-sim.real, -lin.real, rtol=5e-3)
    with_term, without = _linear_modes(model, speed), _linear_modes(model, 0.0)
    shift = np.abs(with_term.imag / without.imag - 1)
    assert np.all(shift > 10e-3), shift  # the tolerance separates the two
