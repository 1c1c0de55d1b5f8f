"""Damped Mathieu stability (Floquet) and the averaged steady amplitude, against closed forms.

Closed forms used (methods-reference sections 3.2 and 10):

* first-order principal zone: unstable if (h/2)^2 > (2 zeta r)^2 + (1 - r^2)^2, r = we/(2 w0);
  at exact tuning this is h > 4 zeta;
* undamped tongue boundaries for y'' + (p + q cos tau) y = 0, p = (w0/we)^2, q = h p:
  first tongue p = 1/4 +- q/2 - q^2/8 -+ q^3/32, second tongue p = 1 - q^2/12 and 1 + 5 q^2/12
  (the Mathieu characteristic values b1, a1, b2, a2 rescaled by p = a/4, q = 2 q~).
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from polarguide.errors import InputError
from polarguide.roll import floquet_multiplier, mathieu_unstable, simulate_1dof, steady_amplitude


def growth(ratio, h, zeta):
    """log of the largest Floquet multiplier: > 0 unstable."""
    return np.log(floquet_multiplier(ratio, h, zeta))


def threshold_h(ratio, zeta, hi=2.0):
    """Smallest h that destabilises at a given ratio (bisection on the Floquet multiplier)."""
    return brentq(lambda h: growth(ratio, h, zeta) - 1e-12, 1e-9, hi, xtol=1e-12)


def boundary_ratio(h, zeta, lo, hi):
    """A stability boundary in the frequency ratio, bracketed by [lo, hi]."""
    return brentq(lambda r: growth(r, h, zeta) - 1e-12, lo, hi, xtol=1e-13)


# ------------------------------------------------------------------------------------------------
@pytest.mark.independent
@pytest.mark.parametrize("zeta", [0.01, 0.02, 0.03, 0.05])
def test_threshold_at_exact_tuning_is_four_zeta(zeta):
    """The Floquet threshold at exact tuning against the first-order closed form h = 4 zeta."""
    h_c = threshold_h(2.0, zeta)
    # first-order theory: 4 zeta; the higher-order shift grows like zeta^2 (measured +0.002 % at
    # 0.01 rising to +0.055 % at 0.05, about 0.22 zeta^2); the bound is twice the largest
    assert h_c == pytest.approx(4 * zeta, rel=1.2e-3)
    assert not mathieu_unstable(2.0, 0.97 * 4 * zeta, zeta)
    assert mathieu_unstable(2.0, 1.03 * 4 * zeta, zeta)


@pytest.mark.independent
def test_threshold_found_by_simulation():
    """Growth or decay of a simulated linear roll brackets the same threshold, h = 4 zeta."""
    zeta = 0.02
    hs = 4 * zeta * np.linspace(0.9, 1.1, 21)
    w0 = 1.0
    res = simulate_1dof(w0, zeta, hs, 2.0 * w0, dt=0.05, duration=2400.0, phi_0=1e-3,
                        record=np.arange(hs.size))
    t = res.history_time[0]
    early = (t >= 400) & (t < 600)
    late = (t >= 2200) & (t <= 2400)
    env_early = np.abs(res.history[:, early]).max(axis=1)
    env_late = np.abs(res.history[:, late]).max(axis=1)
    rate = np.log(env_late / env_early) / 1800.0  # [1/s]
    assert np.all(np.diff(rate) > 0)  # more excitation, faster growth
    assert rate[0] < 0 < rate[-1]
    h_sim = np.interp(0.0, rate, hs)  # zero-growth crossing
    assert h_sim == pytest.approx(4 * zeta, rel=0.02)
    assert h_sim == pytest.approx(threshold_h(2.0, zeta), rel=0.005)
    # first-order growth rate near threshold: w0 (h/4 - zeta) for the dominant mode
    np.testing.assert_allclose(rate, w0 * (hs / 4 - zeta), atol=2e-5)


@pytest.mark.independent
def test_principal_tongue_width_first_order():
    """Small h: the unstable band in we/w0 matches the first-order (averaging) formula."""
    h, zeta = 0.05, 0.005
    left = boundary_ratio(h, zeta, 1.9, 2.0)
    right = boundary_ratio(h, zeta, 2.0, 2.1)

    def first_order(r):
        return (h / 2) ** 2 - (2 * zeta * r) ** 2 - (1 - r**2) ** 2

    r_left = brentq(first_order, 0.95, 1.0)
    r_right = brentq(first_order, 1.0, 1.05)
    width = right - left
    assert width == pytest.approx(2 * (r_right - r_left), rel=0.02)
    assert left == pytest.approx(2 * r_left, abs=0.02 * width)
    assert right == pytest.approx(2 * r_right, abs=0.02 * width)
    mid = 0.5 * (left + right)
    assert mathieu_unstable(mid, h, zeta)
    assert not mathieu_unstable(left - 0.1 * width, h, zeta)
    assert not mathieu_unstable(right + 0.1 * width, h, zeta)


def series_first_tongue(h, sign):
    """p = 1/4 + sign q/2 - q^2/8 - sign q^3/32 with q = h p (fixed point)."""
    p = 0.25
    for _ in range(100):
        q = h * p
        p = 0.25 + sign * q / 2 - q**2 / 8 - sign * q**3 / 32
    return p


@pytest.mark.independent
@pytest.mark.parametrize("h", [0.1, 0.3, 0.6])
def test_undamped_first_tongue_matches_series(h):
    """Undamped first-tongue boundaries against the Mathieu characteristic-value series to q^3."""
    p_lower = series_first_tongue(h, -1.0)
    p_upper = series_first_tongue(h, +1.0)
    # p = (w0/we)^2 -> ratio = p^-1/2; the upper p boundary is the lower ratio boundary
    r_left = boundary_ratio(h, 0.0, 0.9 / np.sqrt(p_upper), 2.0)
    r_right = boundary_ratio(h, 0.0, 2.0, 1.1 / np.sqrt(p_lower))
    # series truncated after q^3: the next term is O(q^4), 1e-5 at h = 0.6 (q ~ 0.15)
    assert r_left**-2 == pytest.approx(p_upper, abs=2e-5)
    assert r_right**-2 == pytest.approx(p_lower, abs=2e-5)


@pytest.mark.independent
@pytest.mark.parametrize("h", [1e-3, 1e-4])
def test_undamped_tongue_touches_ratio_two(h):
    """The undamped principal tongue closes onto ratio 2 with width h (first-order closed form)."""
    assert mathieu_unstable(2.0, h, 0.0)
    # tongue half-width in we/w0 is about h/2; 2h away is outside
    assert not mathieu_unstable(2.0 - 2 * h, h, 0.0)
    assert not mathieu_unstable(2.0 + 2 * h, h, 0.0)
    # and it closes onto the point ratio = 2 as h -> 0
    width = boundary_ratio(h, 0.0, 2.0, 2.0 + 2 * h) - boundary_ratio(h, 0.0, 2.0 - 2 * h, 2.0)
    assert width == pytest.approx(h, rel=0.01)


@pytest.mark.independent
def test_stable_without_excitation():
    """Without excitation the Floquet multiplier equals the closed form exp(-zeta 2 pi / ratio)."""
    ratios = np.concatenate([np.linspace(0.2, 5.0, 97), [2.0, 1.0, 2 / 3, 0.5]])
    for zeta in (0.0, 0.01, 0.1):
        assert not np.any(mathieu_unstable(ratios, 0.0, zeta))
        np.testing.assert_allclose(floquet_multiplier(ratios, 0.0, zeta),
                                   np.exp(-zeta * 2 * np.pi / ratios), rtol=1e-6)


@pytest.mark.independent
def test_second_tongue_near_ratio_one():
    """Second-tongue boundaries against the series p = 1 - q^2/12 and 1 + 5 q^2/12."""
    h = 0.3
    # p = (w0/we)^2 between 1 - q^2/12 and 1 + 5 q^2/12, q ~ h p
    q = h
    p_lo, p_hi = 1 - q**2 / 12, 1 + 5 * q**2 / 12
    r_lo, r_hi = 1 / np.sqrt(p_hi), 1 / np.sqrt(p_lo)
    assert mathieu_unstable(0.5 * (r_lo + r_hi), h, 0.0)
    assert not mathieu_unstable(r_lo - 0.01, h, 0.0)
    assert not mathieu_unstable(r_hi + 0.01, h, 0.0)
    left = boundary_ratio(h, 0.0, r_lo - 0.01, 0.5 * (r_lo + r_hi))
    right = boundary_ratio(h, 0.0, 0.5 * (r_lo + r_hi), r_hi + 0.01)
    # second-order series (q = h p varies across the band; O(q^4) terms)
    assert left == pytest.approx(r_lo, abs=1e-3)
    assert right == pytest.approx(r_hi, abs=1e-3)
    # damping needs a larger h here than in the principal zone (threshold ~ sqrt(zeta))
    assert not mathieu_unstable(1.0, 0.3, 0.05)
    assert mathieu_unstable(2.0, 0.3, 0.05)


@pytest.mark.regression
def test_large_h_slow_excitation_diverges():
    # h > 1 makes the stiffness negative over part of each cycle: slow excitation diverges
    assert floquet_multiplier(0.1, 1.5, 0.05) > 100.0
    # a growth too large for float64 over one period still reports unstable, not NaN
    assert floquet_multiplier(0.05, 400.0, 0.0) == np.inf
    assert mathieu_unstable(0.05, 400.0, 0.0)


@pytest.mark.regression
def test_floquet_resolution_converged():
    zeta = 0.03
    h1 = brentq(lambda h: np.log(floquet_multiplier(2.0, h, zeta, steps_per_cycle=200)), 1e-6, 1)
    h2 = brentq(lambda h: np.log(floquet_multiplier(2.0, h, zeta, steps_per_cycle=400)), 1e-6, 1)
    assert h1 == pytest.approx(h2, rel=1e-6)


@pytest.mark.regression
def test_broadcasting_and_types():
    out = mathieu_unstable(np.array([[1.8], [2.0], [2.2]]), np.array([0.0, 0.1, 0.3, 0.6]), 0.02)
    assert out.shape == (3, 4) and out.dtype == bool
    assert not out[:, 0].any()          # h = 0
    assert out[1, 1:].all()             # exact tuning, h > 4 zeta = 0.08
    scalar = mathieu_unstable(2.0, 0.3, 0.05)
    assert isinstance(scalar, np.bool_) and scalar


@pytest.mark.regression
@pytest.mark.parametrize("args,field", [((0.0, 0.1, 0.01), "frequency_ratio"),
                                        ((2.0, 0.1, -0.01), "zeta"),
                                        ((2.0, np.nan, 0.01), "h")])
def test_bad_input(args, field):
    with pytest.raises(InputError, match=field):
        mathieu_unstable(*args)


# ------------------------------------------------------------------------------------------------
@pytest.mark.independent
def test_steady_amplitude_formula_structure():
    """The averaged steady amplitude against its closed form at exact tuning (methods-reference
    section 10) and its trends."""
    h, zeta, phi_v = 0.1, 0.01, 0.8
    # zero where the root is imaginary: h/2 < 2 zeta r
    assert steady_amplitude(0.03, zeta, 1.0, phi_v) == 0.0
    # at exact tuning a^2 = (4 phi_v^2 / 3) sqrt((h/2)^2 - (2 zeta)^2)
    a = steady_amplitude(h, zeta, 1.0, phi_v)
    assert a**2 == pytest.approx(4 * phi_v**2 / 3 * np.sqrt(0.05**2 - 0.02**2), rel=1e-12)
    # proportional to phi_v, growing with h, shrinking with damping, bent to low frequency
    assert steady_amplitude(h, zeta, 1.0, 2 * phi_v) == pytest.approx(2 * a, rel=1e-12)
    assert steady_amplitude(1.5 * h, zeta, 1.0, phi_v) > a > steady_amplitude(h, 2 * zeta, 1.0,
                                                                             phi_v)
    r = np.linspace(0.96, 1.04, 9)
    assert np.all(np.diff(steady_amplitude(h, zeta, r, phi_v)) <= 0)
    assert steady_amplitude(h, zeta, 1.06, phi_v) == 0.0  # bracket negative above the zone
