"""Tests of polarguide.hydro.damping: the simplified-Ikeda sample of a third-party port, speed corrections,
conversions."""

import warnings

import numpy as np
import pytest
from scipy.integrate import quad

from polarguide.hydro import damping as dm
from polarguide.constants import G, RHO_SEAWATER
from polarguide.errors import InputError, ValidityRangeWarning

# The sample hull of the unit test of rolldecay-estimators (tests/test_simplified_ikeda.py), a third-party
# Python port of the authors' Fortran Roll_Damping.for for Kawahara, Maekawa & Ikeda (STAB 2009). The
# paper prints no such sample; methods-reference §9 (intro) quotes the port's value and its own
# components, computed from the paper's formulas independently of this package.
L = 300.0
B = L / 6.0
D = B / 4.0
CB, CM = 0.65, 0.98
OG = -0.2 * D
PHI = np.radians(10.0)
OMEGA = 0.6 / np.sqrt(B / (2 * G))
BK_B, BK_L = 0.025 * B, 0.2 * L


def sample(**kw):
    args = dict(lpp_m=L, breadth_m=B, draft_m=D, cb=CB, cm=CM, og_m=OG, phi_a_rad=PHI,
                omega_rad_s=OMEGA, bk_breadth_m=BK_B, bk_length_m=BK_L)
    args.update(kw)
    return dm.ikeda_damping(**args)


@pytest.mark.independent
def test_port_unit_test_value_and_reference_components():
    """B44_hat of the sample hull against an independent implementation: the third-party port's unit-test
    value 0.010156148773301035, and the components that methods-reference §9 computed independently from
    the paper's formulas (not published values)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the sample lies inside every validity range
        r = sample()
    reference = {"friction": 0.000015, "wave": 0.003494, "eddy": 0.000995, "bilge_keel": 0.005653}
    for name, ref in reference.items():
        assert abs(float(getattr(r, name)) - ref) <= 5e-7, name  # half a unit of the printed digit
    assert abs(float(r.b44) - 0.010156) <= 5e-7
    # the port's unit test value to 1e-8 (it uses g = 9.81, which moves only B_F by ~1e-9)
    assert float(r.b44) == pytest.approx(0.010156148773301035, abs=1e-8)
    assert float(r.lift) == 0.0 and float(r.omega_hat) == pytest.approx(0.6)


@pytest.mark.regression
def test_no_bilge_keels_no_bilge_keel_damping():
    r = sample(bk_breadth_m=0.0, bk_length_m=0.0)
    assert float(r.bilge_keel) == 0.0
    assert float(r.wave) == pytest.approx(float(sample().wave))


@pytest.mark.equivalence
def test_components_vectorise():
    phis = np.radians([5.0, 10.0, 20.0])
    r = sample(phi_a_rad=phis)
    assert r.b44.shape == (3,)
    assert float(r.b44[1]) == pytest.approx(float(sample().b44), rel=1e-12)
    assert np.all(np.diff(r.eddy) > 0) and np.all(np.diff(r.bilge_keel) > 0)
    np.testing.assert_allclose(r.wave, float(sample().wave))  # wave damping is amplitude-free


@pytest.mark.independent
def test_friction_closed_form():
    """Kato's friction component against the paper's eqs. 20-23, transcribed here."""
    # Kato's formula transcribed from the paper's eqs. 20-23 (methods-reference §9.2, found in the paper),
    # nondimensionalised by rho Vol B^2
    phi, om, nu = PHI, OMEGA, 1.14e-6
    rf = ((0.887 + 0.145 * CB) * (1.7 * D + CB * B) - 2 * OG) / np.pi
    sf = L * (1.75 * D + CB * B)
    cf = 1.328 / np.sqrt(3.22 * rf**2 * phi**2 / (2 * np.pi / om * nu))
    bf = 4 / (3 * np.pi) * RHO_SEAWATER * sf * rf**3 * phi * om * cf
    ref = bf / (RHO_SEAWATER * CB * L * B * D * B**2) * np.sqrt(B / (2 * G))
    assert float(sample().friction) == pytest.approx(ref, rel=1e-12)


# ------------------------------------------------------------------------------------------------
# validity ranges
@pytest.mark.regression
@pytest.mark.parametrize("change, name", [
    (dict(cb=0.45), "cb"), (dict(cm=0.85), "cm"), (dict(draft_m=B / 5.0), "b_over_d"),
    (dict(og_m=0.3 * D), "og_over_d"), (dict(bk_breadth_m=0.1 * B), "bbk_over_b"),
    (dict(bk_length_m=0.5 * L), "lbk_over_l"), (dict(omega_rad_s=1.2 / np.sqrt(B / (2 * G))), "omega_hat"),
])
def test_validity_warning_names_parameter_and_value(change, name):
    with pytest.warns(ValidityRangeWarning) as rec:
        sample(**change)
    msgs = [str(w.message) for w in rec]
    assert any(name in m for m in msgs), msgs
    value = {"cb": "0.45", "cm": "0.85", "b_over_d": "5", "og_over_d": "0.3", "bbk_over_b": "0.1",
             "lbk_over_l": "0.5", "omega_hat": "1.2"}[name]
    assert any(f"{name} = {value}" in m for m in msgs), msgs


@pytest.mark.regression
def test_no_bilge_keel_ratios_checked_without_keels():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sample(bk_breadth_m=0.0, bk_length_m=0.0)
        sample(cb=0.45, check=False)


# ------------------------------------------------------------------------------------------------
# forward speed
@pytest.mark.equivalence
def test_zero_speed_reproduced():
    r0, rv = sample(), sample(speed_m_s=0.0, wave_form="port", wave_ratio_max=12, wave_hat_max=0.005)
    for f in ("friction", "wave", "eddy", "bilge_keel", "lift"):
        assert float(getattr(rv, f)) == float(getattr(r0, f))


@pytest.mark.regression
def test_damping_increases_with_speed_and_eddy_decays():
    speeds = np.array([0.0, 0.5, 2.0, 5.0, 8.0, 12.0])
    r = sample(speed_m_s=speeds)
    assert np.all(r.b44[1:] > r.b44[0])
    # without the wave part (whose speed factor peaks near omega V/g = 0.25) damping rises monotonically:
    # the lift gained outweighs the eddy lost
    assert np.all(np.diff(r.b44 - r.wave) > 0)
    assert np.all(np.diff(r.lift) > 0) and float(r.lift[0]) == 0.0
    assert np.all(np.diff(r.eddy) < 0) and float(r.eddy[-1]) < 0.2 * float(r.eddy[0])
    np.testing.assert_allclose(r.bilge_keel, float(sample().bilge_keel))
    # lift is linear in speed; friction follows 1 + 4.1 V/(omega L); eddy (0.04K)^2/(1+(0.04K)^2)
    np.testing.assert_allclose(r.lift[1:] / speeds[1:], r.lift[-1] / speeds[-1], rtol=1e-12)
    np.testing.assert_allclose(r.friction / r.friction[0], 1 + 4.1 * speeds / (OMEGA * L), rtol=1e-12)
    kk = 0.04 * OMEGA * L / speeds[1:]
    np.testing.assert_allclose(r.eddy[1:] / r.eddy[0], kk**2 / (1 + kk**2), rtol=1e-12)


@pytest.mark.regression
def test_wave_speed_factor_forms():
    om, d = OMEGA, D
    zd = om**2 * d / G
    a1 = 1 + zd**-1.2 * np.exp(-2 * zd)
    a2 = 0.5 + zd**-1 * np.exp(-2 * zd)
    # Ikeda form: continuous at V -> 0, tends to A2 at high speed
    assert dm.wave_speed_factor(om, 1e-3, d) == pytest.approx(1.0, abs=1e-3)
    assert dm.wave_speed_factor(om, 2.0 * G / om, d) == pytest.approx(a2, rel=1e-6)  # Omega = 2
    # the port's transcription (methods-reference §9.7), written out
    v = 4.0
    big = om * v / G
    port = 0.5 * ((a1 + 1) + (a2 - 1) * np.tanh(20 * (big - 0.3)) + (2 * a1 - a2 - 1)
                  * np.exp(-150 * (big - 0.25) ** 2))
    assert dm.wave_speed_factor(om, v, d, form="port") == pytest.approx(port, rel=1e-12)
    assert dm.wave_speed_factor(om, 1e-3, d, form="port") > 1.2  # why it is not the default
    assert dm.wave_speed_factor(om, v, d, form="port", ratio_max=1.5) == pytest.approx(1.5)
    capped = sample(speed_m_s=8.0, wave_hat_max=0.005)
    assert float(capped.wave) == pytest.approx(0.005) and float(sample(speed_m_s=8.0).wave) > 0.005
    with pytest.raises(InputError):
        dm.wave_speed_factor(om, v, d, form="x")


@pytest.mark.regression
def test_lift_closed_form_and_og_sign():
    # The lift form is the port's (methods-reference §9.7, third-party) and the kappa step is recalled:
    # this checks the package's transcription and its OG sign, not an outside value.
    v = 6.0
    for og in (-0.5 * D, 0.0, 0.15 * D):
        lo, lr = 0.3 * D, 0.5 * D
        kn = 2 * np.pi * D / L + 0.3 * (4.1 * B / L - 0.045)  # Cm = 0.98 -> kappa 0.3
        bl = RHO_SEAWATER / 2 * v * L * D * kn * lo * lr * (1 - 1.4 * og / lr + 0.7 * og**2 / (lo * lr))
        ref = bl / (RHO_SEAWATER * CB * L * B * D * B**2) * np.sqrt(B / (2 * G))
        assert float(dm.lift_hat(L, B, D, CB, CM, og, v)) == pytest.approx(ref, rel=1e-12)
    # OG positive down: a CG above the waterline (OG < 0) lengthens the lever to the lift centre
    lifts = [float(dm.lift_hat(L, B, D, CB, CM, og, v)) for og in (-0.5 * D, 0.0, 0.2 * D)]
    assert lifts[0] > lifts[1] > lifts[2] > 0


@pytest.mark.regression
def test_lift_kappa():
    np.testing.assert_allclose(dm.lift_kappa([0.90, 0.92, 0.95, 0.97, 0.98, 0.99]),
                               [0, 0, 0.1, 0.1, 0.3, 0.3])
    assert dm.lift_kappa(0.98, "polynomial") == pytest.approx(106 * 0.07**2 - 700 * 0.07**3)
    assert float(sample(speed_m_s=5.0, kappa="polynomial").lift) != float(sample(speed_m_s=5.0).lift)


# ------------------------------------------------------------------------------------------------
# conversions
def ship_case(scale=1.0):
    lpp, b, d, cb = 262.0 * scale, 40.0 * scale, 12.0 * scale, 0.65
    vol = cb * lpp * b * d
    mass = RHO_SEAWATER * vol
    gm, kxx = 1.5 * scale, 15.6 * scale
    a44 = 0.2 * mass * kxx**2
    inertia = mass * kxx**2 + a44
    omega0 = np.sqrt(mass * G * gm / inertia)
    return b, vol, gm, inertia, omega0


@pytest.mark.independent
def test_zeta_from_hat_matches_dimensional_form():
    """Conversions against the definitions: zeta = B44 / (2 I omega0), and Froude scaling leaves
    zeta unchanged."""
    b, vol, gm, inertia, omega0 = ship_case()
    b44_hat = 0.0045
    b44 = dm.b44_from_hat(b44_hat, vol, b)
    assert dm.b44_hat_from_b44(b44, vol, b) == pytest.approx(b44_hat, rel=1e-12)
    zeta_dim = b44 / (2 * inertia * omega0)
    assert dm.zeta_from_b44_hat(b44_hat, b, gm, omega0) == pytest.approx(zeta_dim, rel=1e-12)
    assert dm.zeta_from_b44(b44, inertia, omega0) == pytest.approx(zeta_dim, rel=1e-12)
    assert 0.01 < zeta_dim < 0.1
    # Froude scaling: the same B44_hat gives the same zeta at any scale (dimensionally consistent)
    b2, vol2, gm2, inertia2, omega02 = ship_case(scale=1 / 40)
    b44_model = dm.b44_from_hat(b44_hat, vol2, b2)
    assert b44_model / b44 == pytest.approx((1 / 40) ** 4.5, rel=1e-12)
    assert dm.zeta_from_b44(b44_model, inertia2, omega02) == pytest.approx(zeta_dim, rel=1e-12)


@pytest.mark.independent
def test_equivalent_linearisation_is_energy_balance():
    """The equivalent linear damping against the energy dissipated over a cycle, integrated by
    scipy's quad."""
    omega, phi_a = 0.25, np.radians(15.0)
    b1, b2, b3 = 4e7, 1.2e10, 3e11
    period = 2 * np.pi / omega

    def rate(t):
        return phi_a * omega * np.cos(omega * t)

    def power(t):
        p = rate(t)
        return (b1 * p + b2 * p * abs(p) + b3 * p**3) * p

    energy = quad(power, 0.0, period, limit=200)[0]
    b_eq = dm.equivalent_linear_b44(omega, phi_a, b1, b2, b3)
    assert energy == pytest.approx(b_eq * np.pi * omega * phi_a**2, rel=1e-9)


@pytest.mark.regression
@pytest.mark.parametrize("cubic", [False, True])
def test_fit_recovers_known_coefficients(cubic):
    omega = 0.22
    amps = np.radians(np.linspace(2.0, 40.0, 15))
    b1, b2, b3 = 5.0e7, 1.2e10, (4.0e11 if cubic else 0.0)
    b_eq = dm.equivalent_linear_b44(omega, amps, b1, b2, b3)
    got = dm.fit_damping_coefficients(amps, b_eq, omega, cubic=cubic)
    want = (b1, b2, b3) if cubic else (b1, b2)
    np.testing.assert_allclose(got, want, rtol=1e-9)


@pytest.mark.regression
def test_fit_of_ikeda_curve():
    om = OMEGA
    amps = np.radians(np.linspace(2.0, 40.0, 20))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ValidityRangeWarning)
        b_eq = dm.b44_from_hat(sample(phi_a_rad=amps).b44, CB * L * B * D, B)
    b1, b2 = dm.fit_damping_coefficients(amps, b_eq, om)
    assert b1 > 0 and b2 > 0
    fit = dm.equivalent_linear_b44(om, amps, b1, b2)
    # the sample's curve is convex in amplitude (bilge-keel term), so b1 + b2 misses by up to ~17 %
    # at 2 deg; the cubic term takes most of that up
    np.testing.assert_allclose(fit, b_eq, rtol=0.2)
    np.testing.assert_allclose(fit[5:], b_eq[5:], rtol=0.06)
    c3 = dm.fit_damping_coefficients(amps, b_eq, om, cubic=True)
    np.testing.assert_allclose(dm.equivalent_linear_b44(om, amps, *c3), b_eq, rtol=0.07)
    assert np.linalg.norm(dm.equivalent_linear_b44(om, amps, *c3) - b_eq) < np.linalg.norm(fit - b_eq)


# ------------------------------------------------------------------------------------------------
# inertia and periods
@pytest.mark.independent
def test_natural_roll_period_closed_form():
    """The natural roll period against T = 2 pi kxx / sqrt(g GM), with and without added
    inertia."""
    mass, gm, kxx = 8.2e7, 1.5, 15.6
    t0 = dm.natural_roll_period(mass, gm, kxx)
    assert t0 == pytest.approx(2 * np.pi * kxx / np.sqrt(G * gm), rel=1e-12)
    a44 = dm.added_roll_inertia(mass, kxx)
    assert a44 == pytest.approx(0.2 * mass * kxx**2)
    assert dm.natural_roll_period(mass, gm, kxx, a44) == pytest.approx(t0 * np.sqrt(1.2), rel=1e-12)
    assert np.isinf(dm.natural_roll_period(mass, -0.1, kxx))
    np.testing.assert_allclose(dm.natural_roll_period(mass, [1.0, 4.0], kxx), t0 * np.sqrt(1.5) / [1, 2])


@pytest.mark.regression
def test_imo_roll_period_shorter_than_natural_period():
    """The IMO coefficient is written here from the same recalled IS Code numbers as the package
    (methods-reference §12a.4, unverified): that line guards the transcription, it is no outside check."""
    lpp, b, d, gm, kxx = 262.0, 40.0, 12.0, 1.5, 15.6
    mass = RHO_SEAWATER * 0.65 * lpp * b * d
    c = dm.imo_roll_coefficient(b, d, lpp)
    assert c == pytest.approx(0.373 + 0.023 * b / d - 0.043 * lpp / 100)
    t_imo = dm.imo_roll_period(b, d, lpp, gm)
    assert t_imo == pytest.approx(2 * c * b / np.sqrt(gm))
    t_nat = dm.natural_roll_period(mass, gm, kxx, dm.added_roll_inertia(mass, kxx))
    print(f"natural roll period {t_nat:.2f} s (kxx 15.6 m + 20 % added inertia), IMO {t_imo:.2f} s")
    # The IMO fit implies a virtual radius of gyration C*B*sqrt(g)/pi = 13.4 m, below this container
    # ship's dry kxx of 15.6 m (0.39 B): it must come out shorter, within 30 %.
    assert 0.7 < t_imo / t_nat < 1.0


@pytest.mark.regression
def test_added_inertia_imo_method():
    b, d, lwl, gm = 32.0, 11.0, 180.0, 1.2
    mass, kxx = 4e7, 0.33 * b
    a44 = dm.added_roll_inertia(mass, kxx, method="imo", breadth_m=b, draft_m=d, lwl_m=lwl)
    assert a44 > 0
    # by construction the IMO-implied inertia reproduces the IMO period exactly
    assert dm.natural_roll_period(mass, gm, kxx, a44) == pytest.approx(
        dm.imo_roll_period(b, d, lwl, gm), rel=1e-12)
    with pytest.warns(ValidityRangeWarning, match="kxx"):
        zero = dm.added_roll_inertia(8e7, 15.6, method="imo", breadth_m=40.0, draft_m=12.0, lwl_m=262.0)
    assert zero == 0.0
    with pytest.raises(InputError):
        dm.added_roll_inertia(mass, kxx, method="imo")


# ------------------------------------------------------------------------------------------------
# particulars -> zeta, b1, b2
DEMO = dict(lpp_m=262.0, breadth_m=40.0, draft_m=12.0, cb=0.65, cm=0.98, kg_m=18.0, gm_m=1.5,
            kxx_m=15.6, bilge_keel_length_m=80.0, bilge_keel_breadth_m=0.4)


@pytest.mark.equivalence
def test_roll_damping_from_particulars_consistent():
    est = dm.roll_damping_from_particulars(DEMO, np.radians(10.0))
    vol = 0.65 * 262 * 40 * 12
    mass = RHO_SEAWATER * vol
    # a second route through the package's own functions: natural frequency, Ikeda at that frequency,
    # zeta = B44_hat B omega_hat / GM
    t0 = dm.natural_roll_period(mass, 1.5, 15.6, 0.2 * mass * 15.6**2)
    assert est.natural_period_s == pytest.approx(t0, rel=1e-12)
    direct = dm.ikeda_damping(262, 40, 12, 0.65, 0.98, 12.0 - 18.0, np.radians(10), 2 * np.pi / t0,
                              0.4, 80.0)
    assert est.b44_hat == pytest.approx(float(direct.b44), rel=1e-12)
    assert est.zeta == pytest.approx(float(dm.zeta_from_b44_hat(direct.b44, 40.0, 1.5, 2 * np.pi / t0)),
                                     rel=1e-10)
    assert 0.005 < est.zeta < 0.1
    # b1, b2 describe the Ikeda curve over 2..40 deg
    amps = np.radians(np.linspace(2, 40, 9))
    b_eq = dm.b44_from_hat(dm.ikeda_damping(262, 40, 12, 0.65, 0.98, -6.0, amps, est.omega0_rad_s, 0.4,
                                            80.0).b44, vol, 40.0)
    np.testing.assert_allclose(dm.equivalent_linear_b44(est.omega0_rad_s, amps, est.b1_nms, est.b2_nms2),
                               b_eq, rtol=0.1)
    print(f"demo: T0 = {est.natural_period_s:.2f} s, zeta(10 deg) = {est.zeta:.4f}, "
          f"b1 = {est.b1_nms:.3g} N m s, b2 = {est.b2_nms2:.3g} N m s^2")


@pytest.mark.regression
def test_roll_damping_from_particulars_trends_and_options():
    z10 = dm.roll_damping_from_particulars(DEMO, np.radians(10.0)).zeta
    z20 = dm.roll_damping_from_particulars(DEMO, np.radians(20.0)).zeta
    moving = dm.roll_damping_from_particulars(dict(DEMO, speed_m_s=8.0), np.radians(10.0))
    assert z20 > z10 and moving.zeta > z10 and float(moving.components.lift) > 0
    og = dm.roll_damping_from_particulars({**{k: v for k, v in DEMO.items() if k != "kg_m"}, "og_m": -6.0})
    assert og.zeta == pytest.approx(z10, rel=1e-12)
    given = dm.roll_damping_from_particulars(dict(DEMO, a44_kgm2=0.0, displacement_t=84000.0))
    assert given.a44_kgm2 == 0.0
    assert given.natural_period_s == pytest.approx(2 * np.pi * 15.6 / np.sqrt(G * 1.5), rel=1e-12)


@pytest.mark.regression
def test_roll_damping_from_particulars_errors_and_single_warning():
    with pytest.raises(InputError, match="breadth_ft"):
        dm.roll_damping_from_particulars(dict(DEMO, breadth_ft=131.0))
    with pytest.raises(InputError, match="kxx_m"):
        dm.roll_damping_from_particulars({k: v for k, v in DEMO.items() if k != "kxx_m"})
    with pytest.raises(InputError, match="og_m"):
        dm.roll_damping_from_particulars(dict(DEMO, og_m=-6.0))
    with pytest.raises(InputError, match="gm_m"):
        dm.roll_damping_from_particulars(dict(DEMO, gm_m=-0.2))
    with pytest.warns(ValidityRangeWarning) as rec:
        dm.roll_damping_from_particulars(dict(DEMO, cb=0.9))
    assert sum("cb = 0.9" in str(w.message) for w in rec) == 1
