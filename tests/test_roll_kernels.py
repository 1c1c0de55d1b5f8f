"""Batched numba roll solvers (1-DOF, 1.5-DOF) against closed forms and the scipy reference.

Ship numbers are a post-Panamax container ship: displacement 7.5e7 kg, total roll inertia
m (16.5 m)^2, GM 1.5 m (T_phi = 27.0 s), KG 18 m.
"""

import numpy as np
import pytest

from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.roll import (mathieu_unstable, simulate_1dof, simulate_15dof, steady_amplitude,
                             wave_slope_moment)
from polarguide.roll import kernels
from polarguide.roll.onehalfdof import heel_polynomials, table_axes
from support.roll_reference import kn_interpolate, reference_1dof, reference_15dof

MASS = 7.5e7
INERTIA = MASS * 16.5**2
GM = 1.5
KG = 18.0
PHI_V = 0.9  # angle of vanishing stability of the Mathieu-form GZ [rad]
W0 = np.sqrt(MASS * G * GM / INERTIA)
DEG = np.pi / 180


def mathieu_table(h, n_s=36, heel_step_deg=2.0, heel_max_deg=70.0):
    """KN(phi, s) = GM (1 + h cos 2 pi s) phi (1 - phi^2/phi_v^2) + KG sin phi on a crest grid."""
    heel = np.radians(np.arange(0.0, heel_max_deg + 1e-9, heel_step_deg))
    s = np.arange(n_s) / n_s
    ph, ss = np.meshgrid(heel, s, indexing="ij")
    kn = GM * (1 + h * np.cos(2 * np.pi * ss)) * ph * (1 - ph**2 / PHI_V**2) + KG * np.sin(ph)
    return kn, heel, s


def amplitude_table(gm_per_m=1 / 6.0, a_max=8.0, n_a=33, heel_step_deg=2.5):
    """KN for irregular seas: GM falls linearly with the signed effective amplitude a [m]."""
    heel = np.radians(np.arange(0.0, 80.0 + 1e-9, heel_step_deg))
    a = np.linspace(-a_max, a_max, n_a)
    ph, aa = np.meshgrid(heel, a, indexing="ij")
    kn = GM * (1 - gm_per_m * aa) * ph * (1 - ph**2 / PHI_V**2) + KG * np.sin(ph)
    return kn, heel, a


def random_phase_series(n_case, duration, dt, sigma, omega_peak, seed, n_comp=60):
    """Narrow-band random-phase series (sum of cosines), one row per case."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(duration / dt)) + 1) * dt
    out = np.empty((n_case, t.size))
    for c in range(n_case):
        w = omega_peak * rng.uniform(0.85, 1.15, n_comp)
        amp = rng.rayleigh(1.0, n_comp)
        amp *= sigma * np.sqrt(2.0 / np.sum(amp**2))
        phase = rng.uniform(0, 2 * np.pi, n_comp)
        out[c] = (amp[:, None] * np.cos(w[:, None] * t + phase[:, None])).sum(axis=0)
    return out


def ship_kwargs(**kw):
    base = dict(inertia=INERTIA, mass=MASS, kg_eff=KG, b1=2 * 0.03 * INERTIA * W0,
                capsize_angle=PHI_V, dt=0.25)
    base.update(kw)
    return base


# ------------------------------------------------------------------------------------------------
# 1-DOF against closed forms
@pytest.mark.independent
def test_free_decay_matches_closed_form():
    """h = 0, linear: phi0 e^(-zeta w0 t)(cos wd t + zeta/sqrt(1-zeta^2) sin wd t)."""
    zeta, phi0 = np.array([0.0, 0.02, 0.1]), 0.1
    res = simulate_1dof(W0, zeta, 0.0, 2 * W0, dt=0.25, duration=600.0, phi_0=phi0,
                        record=[0, 1, 2])
    t = res.history_time
    z = zeta[:, None]
    wd = W0 * np.sqrt(1 - z**2)
    exact = phi0 * np.exp(-z * W0 * t) * (np.cos(wd * t) + z / np.sqrt(1 - z**2) * np.sin(wd * t))
    # RK4 phase error: (w0 dt)^5 / 120 per step -> 1.3e-5 rad after 2400 steps
    phase_error = 2400 * (W0 * 0.25) ** 5 / 120
    np.testing.assert_allclose(res.history, exact, atol=1.5 * phi0 * phase_error)


@pytest.mark.regression
def test_no_parametric_growth_without_gm_variation():
    """Nonlinear restoring, h = 0, tuned encounter: the roll only decays."""
    res = simulate_1dof(W0, 0.02, 0.0, 2 * W0, phi_v=PHI_V, dt=0.25, duration=1800.0,
                        phi_0=10 * DEG, skip=900.0, record=[0])
    assert not res.capsized[0]
    assert res.max_roll[0] < 10 * DEG * np.exp(-0.02 * W0 * 900.0) * 1.05
    assert np.nanmax(np.abs(res.history)) == pytest.approx(10 * DEG, rel=1e-12)


@pytest.mark.independent
@pytest.mark.parametrize("r", [0.98, 0.99, 1.0, 1.01])
def test_steady_amplitude_matches_averaging(r):
    """Small h and zeta near tuning: simulated steady max roll within 6 % of the averaging a
    (measured 2.6-3.1 % below it, the first-order averaging's error at h = 0.1). The averaging
    formula itself is checked against its closed form in tests/test_roll_mathieu.py."""
    h, zeta, phi_v = 0.1, 0.01, 1.0
    res = simulate_1dof(1.0, zeta, h, 2.0 * r, phi_v=phi_v, dt=0.05, duration=3000.0,
                        skip=2000.0, phi_0=0.05)
    a = steady_amplitude(h, zeta, r, phi_v)
    assert a > 0.1
    assert res.max_roll[0] == pytest.approx(a, rel=0.06)


@pytest.mark.regression
def test_more_damping_gives_less_roll():
    kw = dict(phi_v=PHI_V, dt=0.25, duration=2400.0, skip=1200.0, phi_0=5 * DEG)
    linear = simulate_1dof(W0, [0.01, 0.02, 0.03, 0.04], 0.3, 2 * W0, **kw).max_roll
    quad = simulate_1dof(W0, 0.01, 0.3, 2 * W0, quadratic_damping=[0.0, 0.05, 0.1, 0.2],
                         **kw).max_roll
    cubic = simulate_1dof(W0, 0.01, 0.3, 2 * W0, cubic_damping=[0.0, 1.0, 2.0, 4.0],
                          **kw).max_roll
    for series in (linear, quad, cubic):
        assert series[0] > 10 * DEG
        assert np.all(np.diff(series) < 0)


@pytest.mark.regression
def test_roll_appears_only_near_twice_the_natural_frequency():
    ratio = np.linspace(1.4, 2.6, 49)
    h, zeta = 0.2, 0.02
    res = simulate_1dof(W0, zeta, h, ratio * W0, phi_v=PHI_V, dt=0.25, duration=3000.0,
                        skip=2000.0, phi_0=0.5 * DEG)
    unstable = mathieu_unstable(ratio, h, zeta)
    assert unstable.sum() >= 4
    assert np.all(res.max_roll[unstable] > 5 * DEG)
    far = np.abs(ratio - 2.0) > 0.3
    assert np.all(res.max_roll[far] < 0.05 * DEG)
    assert ratio[np.argmax(res.max_roll)] < 2.05  # softening: the peak leans to low frequency


@pytest.mark.regression
def test_port_starboard_symmetry_is_exact():
    kw = dict(phi_v=PHI_V, dt=0.25, duration=1200.0, record=[0, 1])
    res = simulate_1dof(W0, 0.02, 0.3, 2 * W0, phi_0=[3 * DEG, -3 * DEG],
                        phi_dot_0=[0.01, -0.01], quadratic_damping=0.05, **kw)
    np.testing.assert_array_equal(res.history[1], -res.history[0])
    assert res.max_roll[0] == res.max_roll[1] > 10 * DEG
    # an external moment breaks the symmetry unless it is mirrored too
    m = 1e-3 * np.sin(0.3 * np.arange(4801) * 0.25)
    res = simulate_1dof(W0, 0.02, 0.3, 2 * W0, phi_0=[3 * DEG, -3 * DEG],
                        moment=np.stack([m, -m]), **kw)
    np.testing.assert_array_equal(res.history[1], -res.history[0])
    kn, heel, s = mathieu_table(0.3)
    r15 = simulate_15dof(kn, heel, s, **ship_kwargs(duration=1200.0, phi_0=[3 * DEG, -3 * DEG],
                                                    b2=1e9, crest_phase_rate=2 * W0 / (2 * np.pi),
                                                    record=[0, 1]))
    np.testing.assert_array_equal(r15.history[1], -r15.history[0])
    assert r15.max_roll[0] == r15.max_roll[1] > 10 * DEG


# ------------------------------------------------------------------------------------------------
# 1.5-DOF
@pytest.mark.equivalence
def test_table_interpolation_kernel_equals_reference_and_converges():
    kn, heel, s = mathieu_table(0.3, n_s=24, heel_step_deg=2.5, heel_max_deg=60.0)
    table, heel_step, s_first, s_step = table_axes(kn, heel, s, periodic=True)
    rng = np.random.default_rng(3)
    phi = rng.uniform(-1.3, 1.3, 4000)  # includes extrapolation beyond 60 deg
    sv = rng.uniform(-2.0, 3.0, 4000)   # periodic wrap
    poly = heel_polynomials(table)
    out = np.empty(phi.size)
    kernels.evaluate_kn_table(poly, np.zeros(phi.size, np.int64), heel_step, s_first, s_step,
                              True, phi, sv, out)
    ref = kn_interpolate(table[0], heel_step, s_first, s_step, True, phi, sv)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-13)
    # odd in heel exactly
    out_neg = np.empty(phi.size)
    kernels.evaluate_kn_table(poly, np.zeros(phi.size, np.int64), heel_step, s_first, s_step,
                              True, -phi, sv, out_neg)
    np.testing.assert_array_equal(out_neg, -out)

    # the heel spline is O(step^4): the error falls >= 16x per halving of the heel step (s on a
    # node so that only the heel interpolation counts; the cubic part is reproduced exactly)
    def heel_error(step_deg):
        kn, heel, s = mathieu_table(0.3, n_s=24, heel_step_deg=step_deg, heel_max_deg=60.0)
        phi = np.linspace(-np.radians(59.0), np.radians(59.0), 2001)
        got = kn_interpolate(kn, np.radians(step_deg), 0.0, 1 / 24, True, phi, 0.25)
        exact = GM * phi * (1 - phi**2 / PHI_V**2) + KG * np.sin(phi)
        return np.abs(got - exact).max()

    e1, e2 = heel_error(2.0), heel_error(1.0)
    assert e1 < 1e-5 and e1 / e2 > 14.0


@pytest.mark.equivalence
def test_mathieu_form_table_reproduces_1dof():
    h, zeta = 0.25, 0.03
    kn, heel, s = mathieu_table(h, n_s=72, heel_step_deg=1.0)
    ratio = np.array([1.9, 1.95, 2.0, 2.05, 2.3])
    we = ratio * W0
    r15 = simulate_15dof(kn, heel, s, **ship_kwargs(b1=2 * zeta * INERTIA * W0, duration=3000.0,
                                                    skip=2000.0, phi_0=0.05,
                                                    crest_phase_rate=we / (2 * np.pi)))
    r1 = simulate_1dof(W0, zeta, h, we, phi_v=PHI_V, dt=0.25, duration=3000.0, skip=2000.0,
                       phi_0=0.05)
    assert np.all(r1.max_roll[:4] > 4 * DEG) and r1.max_roll[4] < 0.01 * DEG
    np.testing.assert_allclose(np.degrees(r15.max_roll), np.degrees(r1.max_roll), atol=0.05)


@pytest.mark.independent
def test_numba_matches_scipy_reference():
    """Regular and irregular cases, 1-DOF and 1.5-DOF: max roll within 0.5 deg (seen 1e-4)."""
    worst = 0.0

    def compare(a, b):
        # a capsized run's max roll is defined differently (first step beyond vs. the angle)
        np.testing.assert_array_equal(a.capsized, b.capsized)
        np.testing.assert_allclose(a.time_to_capsize, b.time_to_capsize, atol=0.25)
        ok = ~a.capsized
        return np.abs(a.max_roll[ok] - b.max_roll[ok]).max() if ok.any() else 0.0

    # 1-DOF regular, nonlinear damping, with and without an irregular external moment
    m = random_phase_series(1, 600.0, 0.25, 2e-3, W0, seed=5)[0]
    kw = dict(phi_v=PHI_V, dt=0.25, duration=600.0, phi_0=5 * DEG, quadratic_damping=0.05)
    for moment in (None, np.stack([m, m, m])):
        h, we = [0.3, 0.45, 0.45], [2.0 * W0, 1.9 * W0, 2.2 * W0]
        a = simulate_1dof(W0, 0.01, h, we, moment=moment, **kw)
        b = reference_1dof(W0, 0.01, h, we, moment=moment, **kw)
        assert np.all(a.max_roll > 5 * DEG)
        worst = max(worst, compare(a, b))
    # 1.5-DOF regular
    kn, heel, s = mathieu_table(0.35, n_s=24)
    kw = ship_kwargs(duration=400.0, b2=1e9, b3=5e9, phi_0=5 * DEG,
                     crest_phase_rate=[2.0 * W0 / (2 * np.pi), -1.95 * W0 / (2 * np.pi)],
                     crest_phase_0=[0.0, 0.3])
    a, b = simulate_15dof(kn, heel, s, **kw), reference_15dof(kn, heel, s, **kw)
    assert np.all(a.max_roll > 8 * DEG)
    worst = max(worst, compare(a, b))
    # 1.5-DOF irregular: effective-wave amplitude series plus a beam-sea slope moment
    kn, heel, amp = amplitude_table()
    zeta_eff = random_phase_series(3, 600.0, 0.25, 1.0, 2 * W0, seed=11)
    slope = random_phase_series(3, 600.0, 0.25, 0.01, W0, seed=12)
    kw = ship_kwargs(duration=600.0, b2=1e9, phi_0=2 * DEG, s_series=zeta_eff,
                     moment=wave_slope_moment(MASS, GM, slope))
    a, b = simulate_15dof(kn, heel, amp, **kw), reference_15dof(kn, heel, amp, **kw)
    assert np.all(a.max_roll > 3 * DEG) and not a.capsized.any()
    worst = max(worst, compare(a, b))
    assert np.degrees(worst) < 0.5
    assert np.degrees(worst) < 1e-3  # what it really is; the 0.5 deg bar is the project's


@pytest.mark.regression
def test_time_step_convergence():
    """Halving dt (series kept at 0.5 s, interpolated in the kernel) moves max roll < 0.005 deg
    (measured 0.0015 deg for the 1.5-DOF, 0.0016 deg for the 1-DOF: RK4's error at 0.25 s)."""
    kn, heel, amp = amplitude_table()
    zeta_eff = random_phase_series(4, 1200.0, 0.5, 1.5, 2 * W0, seed=21)
    kw = ship_kwargs(duration=1200.0, b2=1e9, phi_0=2 * DEG, s_series=zeta_eff, series_dt=0.5)
    coarse = simulate_15dof(kn, heel, amp, **dict(kw, dt=0.25))
    fine = simulate_15dof(kn, heel, amp, **dict(kw, dt=0.125))
    assert np.sort(coarse.max_roll)[-2] > 25 * DEG and not coarse.capsized.any()
    assert np.degrees(np.abs(coarse.max_roll - fine.max_roll)).max() < 0.005
    r_coarse = simulate_1dof(W0, 0.02, 0.3, 2 * W0, phi_v=PHI_V, dt=0.25, duration=1800.0)
    r_fine = simulate_1dof(W0, 0.02, 0.3, 2 * W0, phi_v=PHI_V, dt=0.125, duration=1800.0)
    assert abs(np.degrees(r_coarse.max_roll - r_fine.max_roll)[0]) < 0.005


@pytest.mark.equivalence
def test_coarse_series_is_interpolated_linearly():
    """A series at 1 s equals, to rounding, its linear upsampling to the solver step."""
    kn, heel, amp = amplitude_table()
    coarse = random_phase_series(2, 600.0, 1.0, 1.5, 2 * W0, seed=31)
    t_fine = np.arange(2401) * 0.25
    fine = np.array([np.interp(t_fine, np.arange(601) * 1.0, row) for row in coarse])
    kw = ship_kwargs(duration=600.0, phi_0=2 * DEG, record=[0, 1])
    a = simulate_15dof(kn, heel, amp, s_series=coarse, series_dt=1.0, **kw)
    b = simulate_15dof(kn, heel, amp, s_series=fine, **kw)
    np.testing.assert_allclose(a.history, b.history, rtol=0, atol=1e-12)


@pytest.mark.independent
def test_beam_sea_moment_gives_linear_forced_response():
    """h = 0, linear restoring, M = Delta g GM slope_a cos(w t): the textbook amplitude."""
    heel = np.radians(np.arange(0.0, 60.0 + 1e-9, 1.0))
    amp = np.array([-1.0, 1.0])
    kn = (GM * heel + KG * np.sin(heel))[:, None] * np.ones(2)
    zeta, slope_a = 0.05, 0.01
    w = W0 * np.array([0.8, 1.0, 1.25])
    t = np.arange(7201) * 0.25
    slope = slope_a * np.cos(w[:, None] * t)
    res = simulate_15dof(kn, heel, amp, **ship_kwargs(b1=2 * zeta * INERTIA * W0,
                                                      duration=1800.0, skip=1200.0, phi_0=0.0,
                                                      s_series=np.zeros((3, t.size)),
                                                      moment=wave_slope_moment(MASS, GM, slope)))
    expected = W0**2 * slope_a / np.sqrt((W0**2 - w**2) ** 2 + (2 * zeta * W0 * w) ** 2)
    # measured 0.02-0.05 % below the textbook amplitude (RK4 at 0.25 s); bound twice that
    np.testing.assert_allclose(res.max_roll, expected, rtol=1e-3)
    assert wave_slope_moment(MASS, GM, 0.01) == pytest.approx(MASS * G * GM * 0.01)


@pytest.mark.independent
def test_capsize_is_detected_with_a_time():
    """Capsize and its time against the scipy solve_ivp reference
    (tests/support/roll_reference.py)."""
    kn, heel, s = mathieu_table(0.9, n_s=24)
    kw = ship_kwargs(duration=900.0, b1=2 * 0.01 * INERTIA * W0, phi_0=5 * DEG,
                     crest_phase_rate=[2.0 * W0 / (2 * np.pi), 3.0 * W0 / (2 * np.pi)],
                     record=[0, 1])
    a = simulate_15dof(kn, heel, s, **kw)
    b = reference_15dof(kn, heel, s, **kw)
    assert a.capsized.tolist() == [True, False] == b.capsized.tolist()
    assert 0 < a.time_to_capsize[0] < 900.0 and np.isnan(a.time_to_capsize[1])
    assert a.time_to_capsize[0] == pytest.approx(b.time_to_capsize[0], abs=0.25)
    assert a.max_roll[0] > PHI_V
    n_run = int(np.ceil(a.time_to_capsize[0] / 0.25))
    assert np.isfinite(a.history[0, :n_run + 1]).all() and np.isnan(a.history[0, n_run + 1:]).all()
    # 1-DOF: the default capsize angle is the angle of vanishing stability
    r = simulate_1dof(W0, 0.01, 0.9, 2 * W0, phi_v=PHI_V, dt=0.25, duration=900.0)
    assert r.capsized[0] and 0 < r.time_to_capsize[0] < 900.0


@pytest.mark.equivalence
def test_results_are_deterministic_and_thread_independent():
    kn, heel, amp = amplitude_table()
    zeta_eff = random_phase_series(40, 600.0, 0.25, 2.0, 2 * W0, seed=41)
    kw = ship_kwargs(duration=600.0, b2=1e9, phi_0=2 * DEG, s_series=zeta_eff, record=[3, 17])
    a = simulate_15dof(kn, heel, amp, **kw)
    b = simulate_15dof(kn, heel, amp, **kw)
    c = simulate_15dof(kn, heel, amp, parallel=False, **kw)
    for other in (b, c):
        np.testing.assert_array_equal(a.max_roll, other.max_roll)
        np.testing.assert_array_equal(a.capsized, other.capsized)
        np.testing.assert_array_equal(a.time_to_capsize, other.time_to_capsize)
        np.testing.assert_array_equal(a.history, other.history)
    r1 = simulate_1dof(W0, 0.02, np.linspace(0, 0.5, 30), 2 * W0, phi_v=PHI_V, dt=0.25,
                       duration=900.0)
    r2 = simulate_1dof(W0, 0.02, np.linspace(0, 0.5, 30), 2 * W0, phi_v=PHI_V, dt=0.25,
                       duration=900.0, parallel=False)
    np.testing.assert_array_equal(r1.max_roll, r2.max_roll)


@pytest.mark.equivalence
def test_multiple_tables_are_selected_per_case():
    kn_low, heel, s = mathieu_table(0.0)
    kn_high, _, _ = mathieu_table(0.4)
    kw = ship_kwargs(duration=1200.0, phi_0=2 * DEG, crest_phase_rate=2 * W0 / (2 * np.pi))
    both = simulate_15dof(np.stack([kn_low, kn_high]), heel, s, table_index=[0, 1, 0], **kw)
    single = simulate_15dof(kn_high, heel, s, **kw)
    assert both.max_roll[0] == both.max_roll[2] <= 2 * DEG
    assert both.max_roll[1] == single.max_roll[0] > 10 * DEG


@pytest.mark.regression
@pytest.mark.parametrize("change,match", [
    (dict(s_series=np.zeros(10)), "exactly one"),
    (dict(capsize_angle=1.5), "capsize_angle"),
    (dict(kn_table_offset=0.01), "zero heel"),
    (dict(crest_phase_rate=None, s_series=np.zeros((1, 100)), s_axis=np.linspace(-1, 1, 36)),
     "covers"),
    (dict(s_axis=np.linspace(0, 1, 36)), "arange"),
    (dict(table_index=3), "table_index"),
])
def test_bad_input_is_rejected(change, match):
    kn, heel, s = mathieu_table(0.2)
    args = dict(kn_table=kn, heel_axis=heel, s_axis=s, crest_phase_rate=0.01,
                **ship_kwargs(duration=100.0))
    offset = change.pop("kn_table_offset", 0.0)
    args.update(change)
    args["kn_table"] = args["kn_table"] + offset
    with pytest.raises(InputError, match=match):
        simulate_15dof(**args)
