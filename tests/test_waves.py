"""Tests of polarguide.sea against closed forms, published numbers and direct (slow) sums."""

import time

import numpy as np
import pytest
from scipy.special import gamma as gamma_fn

from polarguide.sea import effective as effective_mod
from polarguide.sea import encounter as encounter_mod
from polarguide.sea import synthesis
from polarguide.sea import regular as regular_mod
from polarguide.sea import spectra as spectra_mod
from polarguide.constants import G, KNOT
from polarguide.errors import InputError

OM = np.linspace(1e-3, 12.0, 240001)  # fine grid for independent quadrature checks


def m_n(s, n=0):
    return np.trapezoid(OM**n * s, OM)


# ------------------------------------------------------------------------------------------------
# dispersion
@pytest.mark.independent
def test_dispersion_closed_forms():
    """Deep-water dispersion against its closed forms (lambda = g T^2 / 2 pi; Circ.1228's 1.56
    T^2)."""
    t = np.array([5.0, 10.0, 15.0])
    lam = spectra_mod.wave_length(t)
    np.testing.assert_allclose(lam, G * t**2 / (2 * np.pi))
    np.testing.assert_allclose(spectra_mod.wave_period(lam), t)
    np.testing.assert_allclose(spectra_mod.wave_omega(lam), 2 * np.pi / t)
    # k = omega^2/g is the deep-water dispersion relation omega^2 = g k, k = 2 pi / lambda
    np.testing.assert_allclose(spectra_mod.wave_number(2 * np.pi / t), 2 * np.pi / lam)
    assert spectra_mod.wave_length(10.0) == pytest.approx(1.56 * 100, rel=1e-3)  # Circ.1228: lambda = 1.56 T^2


# ------------------------------------------------------------------------------------------------
# spectra
@pytest.mark.independent
@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_hs_and_peak(gamma):
    """JONSWAP against quadrature: Hs from m0, the peak frequency and the peak value."""
    s = spectra_mod.jonswap(OM, 5.0, 11.0, gamma)
    # measured 1.4-3.2e-6 (the quadrature grid's truncation at 12 rad/s); bound 3 times that
    assert 4 * np.sqrt(m_n(s)) == pytest.approx(5.0, rel=1e-5)
    assert OM[np.argmax(s)] == pytest.approx(2 * np.pi / 11.0, abs=1e-4)
    # the peak value is gamma times the Pierson-Moskowitz shape, times the normalisation
    wp = 2 * np.pi / 11.0
    pm_peak = 5.0 / 16.0 * 25.0 / wp * np.exp(-1.25)
    norm = 1.0 / (1.0 + 5.0 * np.trapezoid(  # independent: excess of gamma^r over PM
        (OM / wp) ** -5 * np.exp(-1.25 * (OM / wp) ** -4)
        * (gamma ** np.exp(-((OM / wp - 1) ** 2) / (2 * np.where(OM <= wp, 0.07, 0.09) ** 2)) - 1),
        OM / wp))
    assert spectra_mod.jonswap(wp, 5.0, 11.0, gamma) == pytest.approx(norm * gamma * pm_peak, rel=1e-4)


@pytest.mark.regression
def test_jonswap_dnv_normalisation_close_to_exact():
    s_exact = spectra_mod.jonswap(OM, 4.0, 10.0, 3.3)
    s_dnv = spectra_mod.jonswap(OM, 4.0, 10.0, 3.3, normalisation="dnv")
    assert 4 * np.sqrt(m_n(s_dnv)) == pytest.approx(4.0, rel=0.01)
    assert not np.allclose(s_exact, s_dnv, rtol=1e-4)
    with pytest.raises(InputError):
        spectra_mod.jonswap(OM, 4.0, 10.0, 3.3, normalisation="goda")


@pytest.mark.equivalence
def test_jonswap_gamma_one_is_bretschneider():
    np.testing.assert_allclose(spectra_mod.jonswap(OM, 3.0, 9.0, 1.0), spectra_mod.bretschneider(OM, 3.0, 9.0),
                               rtol=1e-12, atol=0)


@pytest.mark.independent
def test_bretschneider_tz_formula_and_periods():
    """The Bretschneider Tz form against its closed form, its period ratios 1.086 and 1.408, and
    the ITTC 173/691 form."""
    hs, tz = 5.5, 10.5
    s = spectra_mod.bretschneider_tz(OM, hs, tz)
    # closed form of methods-reference §7, written out here
    wz4 = (2 * np.pi / tz) ** 4
    np.testing.assert_allclose(s, hs**2 / (4 * np.pi) * wz4 * OM**-5 * np.exp(-wz4 / np.pi * OM**-4),
                               rtol=1e-12)
    assert 4 * np.sqrt(m_n(s)) == pytest.approx(hs, rel=5e-6)   # measured 1e-6
    assert 2 * np.pi * np.sqrt(m_n(s) / m_n(s, 2)) == pytest.approx(tz, rel=2e-3)  # Tz back
    t1 = 2 * np.pi * m_n(s) / m_n(s, 1)
    assert t1 / tz == pytest.approx(1.086, abs=1e-3)
    tp = 2 * np.pi / OM[np.argmax(s)]
    assert tp / tz == pytest.approx(1.408, abs=1e-3)
    # the "173 Hs^2/T1^4" ITTC form with T1 = 1.086 Tz (its constants are rounded to 3 digits)
    t1r = 1.086 * tz
    ittc = 173 * hs**2 / t1r**4 * OM**-5 * np.exp(-691 / (t1r**4 * OM**4))
    i = slice(20000, 120000)
    np.testing.assert_allclose(s[i], ittc[i], rtol=6e-3)


@pytest.mark.independent
def test_bretschneider_tp_equals_tz_form():
    """Tp from Tz against the closed form Tz (5 pi / 4)^(1/4), and the two spectrum forms agree."""
    tz = 8.5
    tp = spectra_mod.tp_from_tz(tz, "bretschneider")
    assert tp == pytest.approx(tz * (5 * np.pi / 4) ** 0.25, rel=1e-12)
    np.testing.assert_allclose(spectra_mod.bretschneider(OM, 3.5, tp), spectra_mod.bretschneider_tz(OM, 3.5, tz),
                               rtol=1e-10, atol=1e-300)


@pytest.mark.independent
def test_period_ratios_bretschneider_closed_form():
    """Bretschneider period ratios against their closed forms ((5 pi / 4)^(1/4), pi^(1/4) /
    Gamma(3/4))."""
    tz_tp, t1_tp = spectra_mod.spectral_period_ratios("bretschneider")
    assert 1 / tz_tp == pytest.approx((5 * np.pi / 4) ** 0.25, rel=1e-12)
    assert t1_tp / tz_tp == pytest.approx(np.pi**0.25 / gamma_fn(0.75), rel=1e-12)
    assert 1 / tz_tp == pytest.approx(1.408, abs=5e-4)
    assert t1_tp / tz_tp == pytest.approx(1.086, abs=5e-4)
    assert spectra_mod.t1_from_tp(spectra_mod.tp_from_tz(10.0, "bretschneider"), "bretschneider") == pytest.approx(10.864,
                                                                                               abs=1e-3)


@pytest.mark.independent
@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_period_ratios(gamma):
    """JONSWAP period ratios against spectral moments by quadrature and the DNV-RP-C205
    regressions."""
    tz_tp, t1_tp = spectra_mod.spectral_period_ratios("jonswap", gamma)
    # independent: moments of the spectrum on a wide grid
    s = spectra_mod.jonswap(OM, 1.0, 10.0, gamma)
    assert 2 * np.pi * np.sqrt(m_n(s) / m_n(s, 2)) / 10.0 == pytest.approx(tz_tp, rel=2e-3)
    assert 2 * np.pi * m_n(s) / m_n(s, 1) / 10.0 == pytest.approx(t1_tp, rel=2e-4)
    # DNV-RP-C205 (sec. 3.5.5) regressions for 1 <= gamma <= 7
    assert tz_tp == pytest.approx(0.6673 + 0.05037 * gamma - 0.006230 * gamma**2
                                  + 0.0003341 * gamma**3, rel=2e-3)
    assert t1_tp == pytest.approx(0.7303 + 0.04936 * gamma - 0.006556 * gamma**2
                                  + 0.0003610 * gamma**3, rel=3e-3)
    # conversions invert each other, and the array path agrees with the scalar one
    assert spectra_mod.tp_from_tz(spectra_mod.tz_from_tp(12.0, "jonswap", gamma), "jonswap", gamma) == pytest.approx(12.0)
    assert spectra_mod.tp_from_t1(spectra_mod.t1_from_tp(12.0, "jonswap", gamma), "jonswap", gamma) == pytest.approx(12.0)
    arr = spectra_mod.spectral_period_ratios("jonswap", np.array([gamma, 1.0]))
    assert arr[0][0] == pytest.approx(tz_tp, rel=1e-12) and arr[1][0] == pytest.approx(t1_tp, rel=1e-12)


@pytest.mark.regression
def test_wave_spectrum_dispatch_and_errors():
    np.testing.assert_allclose(spectra_mod.wave_spectrum(OM, 3.0, tz_s=8.0, spectrum="bretschneider"),
                               spectra_mod.bretschneider_tz(OM, 3.0, 8.0), rtol=1e-10, atol=1e-300)
    np.testing.assert_allclose(spectra_mod.wave_spectrum(OM, 3.0, 9.0), spectra_mod.jonswap(OM, 3.0, 9.0, 3.3))
    with pytest.raises(InputError):
        spectra_mod.wave_spectrum(OM, 3.0, 9.0, tz_s=8.0)
    with pytest.raises(InputError):
        spectra_mod.wave_spectrum(OM, 3.0, 9.0, spectrum="pm")
    assert spectra_mod.jonswap(0.0, 3.0, 9.0) == 0.0 and spectra_mod.bretschneider_tz(0.0, 3.0, 9.0) == 0.0


# ------------------------------------------------------------------------------------------------
# encounter
@pytest.mark.independent
def test_encounter_frequency_directions():
    """Encounter frequency against the closed form omega + omega^2 U cos(mu) / g in head,
    following and beam seas."""
    om, u = 0.6, 8.0
    head = encounter_mod.encounter_frequency(om, u, np.pi)
    foll = encounter_mod.encounter_frequency(om, u, 0.0)
    beam = encounter_mod.encounter_frequency(om, u, np.pi / 2)
    assert head == pytest.approx(om + om**2 * u / G)
    assert head > om > foll
    assert beam == pytest.approx(om, abs=1e-12)
    # ship faster than the waves in following seas: signed frequency negative, crest moves aft
    assert encounter_mod.encounter_frequency_signed(1.2, 12.0, 0.0) < 0
    assert encounter_mod.encounter_frequency(1.2, 12.0, 0.0) == pytest.approx(abs(1.2 - 1.44 * 12 / G))
    np.testing.assert_allclose(encounter_mod.encounter_frequency(np.array([0.3, 0.6]), 0.0, np.pi), [0.3, 0.6])


@pytest.mark.independent
def test_encounter_period_matches_circ1228():
    """Encounter period against the Circ.1228 formula T_E = 3 T_W^2 / (3 T_W + V cos(alpha))."""
    # Circ.1228: TE = 3 TW^2 / (3 TW + V cos(alpha)), V in knots, alpha = 0 head seas
    for tw, v_kn, alpha in [(10.0, 15.0, 0.0), (8.0, 20.0, 30.0), (12.0, 10.0, 180.0)]:
        mu = np.pi - np.radians(alpha)
        te = encounter_mod.encounter_period(tw, v_kn * KNOT, mu)
        # the Circular's 3 is g / (2 pi) in knots (3.03) rounded: measured at most 0.47 % apart,
        # so 1.5 % is about three times the rounding
        assert te == pytest.approx(3 * tw**2 / (3 * tw + v_kn * np.cos(np.radians(alpha))), rel=0.015)
    assert encounter_mod.encounter_period(8.0, G * 8.0 / (2 * np.pi), 0.0) > 1e9  # riding with the wave
    assert np.isinf(encounter_mod.encounter_period(2 * np.pi, G, 0.0))


# ------------------------------------------------------------------------------------------------
# irregular seas
def direct_sum(real, x, t):
    """Slow earth-frame sum eta = sum a cos(k (X - x_s) cos mu ... ) written from the physics, not the FFT."""
    om, a, eps, mu = real.omega, real.amplitude, real.phase, real.mu
    k = om**2 / G
    u = real.speed_m_s[real.case]
    out = np.zeros((len(x), len(t)))
    for i, xi in enumerate(x):
        big_x = u[:, None] * t + xi  # earth-frame position of the hull point
        out[i] = np.sum(a[:, None] * np.cos(k[:, None] * big_x * np.cos(mu)[:, None]
                                            - om[:, None] * t + eps[:, None]), axis=0)
    return out


@pytest.mark.independent
@pytest.mark.parametrize("speed, heading", [(0.0, np.pi), (8.0, np.pi), (6.0, 2.3), (7.0, np.pi / 2),
                                            (5.0, 0.0), (9.0, 0.4), (3.0, 0.0)])
def test_fft_elevation_equals_direct_sum(speed, heading):
    """FFT elevation against a direct sum of the same components written here from the physics."""
    real = synthesis.irregular_sea(4.0, 10.0, speed, heading, duration_s=120.0, dt_s=0.5, seed=7)
    x = np.array([-60.0, 0.0, 35.0, 110.0])
    eta = synthesis.elevation(real, x)
    ref = direct_sum(real, x, real.time_s)
    assert eta.shape == (4, real.n_t)
    np.testing.assert_allclose(eta, ref, atol=1e-9 * np.abs(ref).max())
    assert np.abs(ref).max() > 0.5


@pytest.mark.independent
def test_roots_of_following_sea_bins():
    """Following-sea components against the closed-form roots of omega_e = |omega - U cos(mu)
    omega^2 / g|: each sits on a bin of the encounter grid, up to three share one (only below the
    fold), and the ship overtakes those above g / (U cos mu)."""
    real = synthesis.irregular_sea(5.0, 12.0, 10.0, 0.2, 600.0, 0.25, seed=1)
    c = 10.0 * np.cos(0.2) / G
    j = np.abs(real.omega - c * real.omega**2) / real.d_omega_e
    np.testing.assert_allclose(j, np.rint(j), rtol=0, atol=1e-6)
    j = np.rint(j).astype(int)
    counts = np.bincount(j, minlength=real.n_bins)
    assert counts.max() == 3 and counts.min() >= 1
    # 3 roots only below the fold value g/(4 U cos mu)
    assert real.omega_e[counts == 3].max() <= 1 / (4 * c) + 1e-12
    _, _, _, _, sign, _ = real._active
    above = (real.omega > 1 / c) & (j > 0)  # bin 0: omega_e = 0, sign immaterial
    assert np.all(sign[above] == -1.0) and np.all(sign[real.omega < 1 / c] == 1.0)
    head = synthesis.irregular_sea(5.0, 12.0, 10.0, np.pi, 600.0, 0.25, seed=1)
    j_head = np.rint(np.abs(head.omega_e_signed) / head.d_omega_e).astype(int)
    assert np.bincount(j_head).max() == 1


@pytest.mark.independent
@pytest.mark.parametrize("speed, heading", [(0.0, 0.0), (12.0, np.pi), (8.0, np.pi / 2), (5.0, 0.0),
                                            (10.0, 0.0), (12.0, 0.3), (15.0, 0.0)])
def test_variance_conserved_including_the_fold(speed, heading):
    """The realised variance against Hs^2 / 16, including the fold of following seas."""
    # U = 10 following: fold omega* = g/(2U) = 0.49 rad/s sits on the peak (0.52 rad/s)
    real = synthesis.irregular_sea(5.0, 12.0, speed, heading, 1800.0, 0.2, seed=3)
    assert real.variance_m2 == pytest.approx((5.0 / 4) ** 2, rel=1e-3)  # 8 omega_p cut: 0.03 %
    assert np.all(np.isfinite(real.amplitude))
    # records: roots sharing a bin interfere within one record (strongly at the fold), so check the
    # ensemble mean of the sample variance over 40 seeds, within 4 standard errors
    batch = synthesis.irregular_sea_batch(5.0, 12.0, speed, heading, range(40), 1800.0, 0.2)
    v = synthesis.elevation(batch, [0.0])[:, 0].var(axis=1) / (5.0 / 4) ** 2
    assert abs(v.mean() - 1.0) < 4 * v.std() / np.sqrt(40) + 0.01


@pytest.mark.independent
@pytest.mark.parametrize("method", ["encounter grid", "equal energy"])
@pytest.mark.parametrize("speed, heading", [(8.0, 0.0), (4.0, 0.0), (5.0, np.pi), (6.0, 2.0)])
def test_record_autocovariance_follows_the_encounter_spectrum(method, speed, heading):
    """Both ways of drawing a long-crested sea against quadrature on the wave frequency:
    the ensemble autocovariance of the elevation at midship, R(tau) = int S(omega)
    cos(|omega - omega^2 U cos(mu)/g| tau) d omega at lags 0 (m0) to 50 s, and Gaussian
    statistics. Following seas at 8 m/s put the fold (3 wave frequencies per encounter
    frequency) on the spectral peak. 160 one-hour records; measured: every lag within 2.4
    standard errors of the ensemble, skewness below 0.005, kurtosis 2.91 (the encounter grid at
    the fold: few bins with fixed amplitudes) to 3.06. Bounds: 4 standard errors + 0.002 m0,
    skewness 0.03, kurtosis 3 +- 0.15."""
    hs, tp, duration, dt, n = 5.0, 12.0, 3600.0, 0.5, 160
    seeds = [[3, r] for r in range(n)]
    wp = 2 * np.pi / tp
    if method == "encounter grid":
        sea = synthesis.irregular_sea_batch(hs, tp, speed, heading, seeds, duration, dt)
        band, m0 = (1e-9, 8.0), None                  # the spectrum itself, cut at 8 omega_p
    else:
        system = synthesis.WaveSystem(hs, tp, np.degrees(heading), spreading_s=np.inf)
        sea = synthesis.short_crested_sea_batch([system], speed, seeds, duration, dt)
        band, m0 = (synthesis.OMEGA_MIN_FACTOR, synthesis.OMEGA_MAX_FACTOR), (hs / 4) ** 2
    om = np.linspace(band[0] * wp, band[1] * wp, 200001)
    s = spectra_mod.jonswap(om, hs, tp)
    if m0 is not None:                                # equal energy: the band carries all of m0
        s = s * m0 / np.trapezoid(s, om)
    we = np.abs(om - om**2 * speed * np.cos(heading) / G)
    s = np.where(we < np.pi / dt, s, 0.0)             # above Nyquist nothing is synthesised
    lags = np.array([0, 6, 16, 40, 100])               # samples: 0, 3, 8, 20, 50 s
    ref = np.array([np.trapezoid(s * np.cos(we * lag * dt), om) for lag in lags])
    eta = synthesis.elevation(sea, [0.0])[:, 0]
    n_t = eta.shape[1]
    per_record = np.array([np.mean(eta[:, :n_t - lag] * eta[:, lag:], axis=1) for lag in lags])
    got = per_record.mean(axis=1)
    se = per_record.std(axis=1) / np.sqrt(n)
    assert np.all(np.abs(got - ref) < 4 * se + 0.002 * ref[0]), (got - ref) / ref[0]
    x = eta.ravel()
    assert abs(np.mean(x**3) / np.mean(x**2) ** 1.5) < 0.03
    assert np.mean(x**4) / np.mean(x**2) ** 2 == pytest.approx(3.0, abs=0.15)


@pytest.mark.regression
def test_fold_amplitudes_stay_finite():
    u, mu = 10.0, 0.0
    real = synthesis.irregular_sea(5.0, 12.0, u, mu, 1800.0, 0.2, seed=3)
    fold = G / (4 * u)
    i = np.argmin(np.abs(real.omega_e - fold))
    # the biggest component is no larger than the whole spectrum within +-0.1 rad/s of omega*
    wide = np.linspace(G / (2 * u) - 0.1, G / (2 * u) + 0.1, 2001)
    bound = np.sqrt(2 * np.trapezoid(spectra_mod.jonswap(wide, 5.0, 12.0), wide))
    assert real.amplitude.max() < bound
    j = np.rint(np.abs(real.omega_e_signed) / real.d_omega_e)
    below_fold = (j >= i - 3) & (j <= i) & (real.omega < G / u)  # the two branches that meet there
    assert real.amplitude[below_fold].sum() > 0


@pytest.mark.regression
def test_seed_reproducible_and_independent():
    a = synthesis.irregular_sea(3.0, 9.0, 6.0, 2.5, 1800.0, 0.25, seed=11)
    b = synthesis.irregular_sea(3.0, 9.0, 6.0, 2.5, 1800.0, 0.25, seed=11)
    c = synthesis.irregular_sea(3.0, 9.0, 6.0, 2.5, 1800.0, 0.25, seed=12)
    ea, eb, ec = (synthesis.elevation(r, [0.0])[0] for r in (a, b, c))
    np.testing.assert_array_equal(ea, eb)
    assert abs(np.corrcoef(ea, ec)[0, 1]) < 0.1
    assert not np.allclose(ea, ec)


@pytest.mark.regression
def test_no_repeat_within_run():
    real = synthesis.irregular_sea(3.0, 9.0, 0.0, np.pi, 1000.0, 0.5, seed=1)
    assert real.n_fft * real.dt_s >= 1000.0
    assert real.n_t == 2001 and real.time_s[-1] == pytest.approx(1000.0)
    assert real.d_omega_e == pytest.approx(2 * np.pi / (real.n_fft * real.dt_s))


@pytest.mark.regression
def test_head_seas_crests_run_bow_to_stern():
    lag = {}
    for name, u, mu in [("head", 8.0, np.pi), ("overtaken", 2.0, 0.0), ("overtaking", 14.0, 0.0)]:
        real = synthesis.irregular_sea(4.0, 10.0 if name != "overtaking" else 6.0, u, mu, 1200.0, 0.25, seed=2)
        bow, stern = synthesis.elevation(real, [50.0, -50.0])
        xc = np.correlate(stern - stern.mean(), bow - bow.mean(), mode="full")
        lag[name] = (np.argmax(xc) - (len(bow) - 1)) * real.dt_s  # stern(t) ~ bow(t - lag)
    assert lag["head"] > 0          # bow sees the crest first
    assert lag["overtaken"] < 0     # waves faster than the ship: stern first
    assert lag["overtaking"] > 0    # ship overtakes short waves: crests move aft again
    # head seas: crest speed along the hull c + U = g/omega_p + U ~ 15.6 + 8 m/s over 100 m
    assert lag["head"] == pytest.approx(100.0 / (G * 10.0 / (2 * np.pi) + 8.0), rel=0.35)


@pytest.mark.equivalence
def test_batch_equals_single_and_shapes():
    hs = np.array([3.0, 5.0, 4.0])
    tp = np.array([9.0, 12.0, 10.0])
    u = np.array([0.0, 10.0, 6.0])
    mu = np.array([np.pi, 0.0, 1.2])
    seeds = [4, 5, (6, 1)]
    batch = synthesis.irregular_sea_batch(hs, tp, u, mu, seeds, 600.0, 0.25)
    zb = synthesis.effective_wave(batch, 262.0)
    eb = synthesis.elevation(batch, [0.0, 40.0])
    sb = synthesis.wave_slope_midship(batch)
    assert zb.shape == (3, batch.n_t) and eb.shape == (3, 2, batch.n_t) and sb.shape == zb.shape
    for i in range(3):
        single = synthesis.irregular_sea(hs[i], tp[i], u[i], mu[i], 600.0, 0.25, seed=seeds[i])
        np.testing.assert_allclose(synthesis.effective_wave(single, 262.0), zb[i], atol=1e-12)
        np.testing.assert_allclose(synthesis.elevation(single, [0.0, 40.0]), eb[i], atol=1e-12)
        np.testing.assert_allclose(synthesis.wave_slope_midship(single), sb[i], atol=1e-12)


@pytest.mark.regression
def test_batch_speed():
    n = 200
    rng = np.random.default_rng(0)
    args = (rng.uniform(2, 8, n), rng.uniform(7, 16, n), rng.uniform(0, 12, n),
            rng.uniform(0, np.pi, n), range(n), 1800.0, 0.25)
    synthesis.irregular_sea_batch(3.0, 9.0, 5.0, 1.0, range(2), 100.0, 0.25)  # warm-up
    t0 = time.perf_counter()
    batch = synthesis.irregular_sea_batch(*args)
    z = synthesis.effective_wave(batch, 262.0)
    s = synthesis.wave_slope_midship(batch)
    elapsed = time.perf_counter() - t0
    print(f"200 cases x 1800 s at dt = 0.25 s: {elapsed:.2f} s (build + effective wave + slope)")
    assert z.shape == s.shape == (n, 7201)
    assert elapsed < 5.0


@pytest.mark.regression
def test_input_errors():
    with pytest.raises(InputError, match="hs_m"):
        synthesis.irregular_sea(-1.0, 9.0, 5.0, 0.0, 100.0, 0.5, seed=1)
    with pytest.raises(InputError, match="dt_s"):
        synthesis.irregular_sea(1.0, 9.0, 5.0, 0.0, 100.0, 0.0, seed=1)
    with pytest.raises(InputError, match="speed_m_s"):
        synthesis.irregular_sea(1.0, 9.0, -5.0, 0.0, 100.0, 0.5, seed=1)
    with pytest.raises(InputError, match="seeds"):
        synthesis.irregular_sea_batch([1.0, 2.0, 3.0], 9.0, 5.0, 0.0, [1, 2], 100.0, 0.5)
    calm = synthesis.irregular_sea(0.0, 9.0, 5.0, 0.0, 100.0, 0.5, seed=1)
    assert np.all(synthesis.elevation(calm, [0.0]) == 0.0)


# ------------------------------------------------------------------------------------------------
# Grim's effective wave
@pytest.mark.independent
def test_rho_limits_and_closed_form():
    """Grim's ratio against its closed form 2 x sin(x) / (pi^2 - x^2) and its limits."""
    lpp = 262.0
    om_l = np.sqrt(2 * np.pi * G / lpp)  # lambda = L
    assert effective_mod.effective_wave_ratio(om_l, lpp) == pytest.approx(1.0, abs=1e-12)
    assert effective_mod.effective_wave_ratio(om_l * (1 + 1e-9), lpp) == pytest.approx(1.0, abs=1e-8)
    assert effective_mod.rho(1e-4, lpp) == pytest.approx(0.0, abs=1e-12)
    om = np.array([0.2, 0.35, 0.6, 0.9])
    x = om**2 * lpp / (2 * G)
    np.testing.assert_allclose(effective_mod.effective_wave_ratio(om, lpp), 2 * x * np.sin(x) / (np.pi**2 - x**2),
                               rtol=1e-12)
    # heading: k -> k |cos mu|; beam seas give no effective wave; head == following
    np.testing.assert_allclose(effective_mod.rho(om, lpp, np.radians(60)),
                               effective_mod.rho(om * np.sqrt(0.5), lpp, np.pi), rtol=1e-12)
    np.testing.assert_allclose(effective_mod.rho(om, lpp, np.pi / 2), 0.0, atol=1e-12)
    np.testing.assert_allclose(effective_mod.rho(om, lpp, 0.0), effective_mod.rho(om, lpp, np.pi), rtol=1e-12)


@pytest.mark.independent
def test_rho_is_least_squares_fit():
    """Grim's ratio against the least-squares fit of the wave to cos(2 pi x / L), integrated
    here."""
    lpp = 200.0
    xi = np.linspace(-lpp / 2, lpp / 2, 20001)
    basis = np.cos(2 * np.pi * xi / lpp)
    for om, mu in [(0.3, np.pi), (0.555, 0.0), (0.8, 2.5), (1.1, np.pi)]:
        kx = om**2 / G * np.cos(mu)
        fit = np.trapezoid(np.cos(kx * xi) * basis, xi) / np.trapezoid(basis**2, xi)
        assert effective_mod.rho(om, lpp, mu) == pytest.approx(fit, abs=1e-6)


@pytest.mark.independent
def test_effective_wave_std_worked_numbers():
    """Effective-wave standard deviation against the worked numbers of methods-reference section
    8 and an independent quadrature."""
    # methods-reference §8 (Bretschneider, Tz form, L = 262 m).  The reference's own quadrature
    # returns Hs = 5.503 for 5.5 (+0.05 %), which is why its figures sit ~0.1 % above ours.
    s1 = effective_mod.effective_wave_std(262.0, 5.5, tz_s=10.5, spectrum="bretschneider")
    s2 = effective_mod.effective_wave_std(262.0, 3.5, tz_s=8.5, spectrum="bretschneider")
    print(f"sigma_eff = {s1:.4f} m (ref 0.994), {s2:.4f} m (ref 0.589)")
    assert s1 == pytest.approx(0.994, rel=1.5e-3)
    assert s2 == pytest.approx(0.589, rel=1.5e-3)
    assert 4 * s1 == pytest.approx(3.974, rel=1.5e-3)
    assert 4 * s2 == pytest.approx(2.354, rel=1.5e-3)
    # independent quadrature of rho^2 S
    s = spectra_mod.bretschneider_tz(OM, 5.5, 10.5)
    x = OM**2 * 262.0 / (2 * G)
    assert s1 == pytest.approx(np.sqrt(np.trapezoid((2 * x * np.sin(x) / (np.pi**2 - x**2)) ** 2 * s, OM)),
                               rel=1e-5)
    np.testing.assert_allclose(effective_mod.effective_wave_std(262.0, [5.5, 3.5], tz_s=[10.5, 8.5],
                                                    spectrum="bretschneider"), [s1, s2], rtol=1e-12)
    assert effective_mod.effective_wave_std(262.0, 5.5, 12.0, heading_rad=np.pi / 2) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.independent
def test_effective_wave_series_is_hull_fit():
    """The effective-wave series against the least-squares fit of the elevation along the hull."""
    lpp = 200.0
    real = synthesis.irregular_sea(5.0, 11.0, 7.0, 2.6, 300.0, 0.5, seed=5)
    zeta = synthesis.effective_wave(real, lpp)
    xi = np.linspace(-lpp / 2, lpp / 2, 201)
    eta = synthesis.elevation(real, xi)
    basis = np.cos(2 * np.pi * xi / lpp)
    fit = np.trapezoid(eta * basis[:, None], xi, axis=0) / np.trapezoid(basis**2, xi)
    np.testing.assert_allclose(zeta, fit, atol=2e-3 * np.abs(fit).max())


@pytest.mark.equivalence
def test_effective_wave_series_std():
    real = synthesis.irregular_sea(5.5, None, 0.0, np.pi, 3600.0, 0.5, seed=9, spectrum="bretschneider",
                           tz_s=10.5)
    zeta = synthesis.effective_wave(real, 262.0)
    sigma = effective_mod.effective_wave_std(262.0, 5.5, tz_s=10.5, spectrum="bretschneider")
    weights = effective_mod.rho(np.nan_to_num(real.omega), 262.0, np.pi) * real.amplitude
    # the realised spectrum: amplitudes from the spectrum, so only its discretisation (measured
    # 2e-6); one record: random phases over a record shorter than the FFT period (measured 0.23 %)
    assert np.sqrt(0.5 * np.sum(weights**2)) == pytest.approx(sigma, rel=1e-5)
    assert zeta.std() == pytest.approx(sigma, rel=0.01)
    assert np.allclose(synthesis.effective_wave(synthesis.irregular_sea(5.0, 10.0, 3.0, np.pi / 2, 100.0, 0.5, seed=1),
                                        262.0), 0.0, atol=1e-12)


@pytest.mark.independent
def test_wave_slope_midship_is_transverse_derivative():
    """Midship slope against a finite difference of a direct sum written here."""
    real = synthesis.irregular_sea(4.0, 9.0, 5.0, 2.0, 120.0, 0.5, seed=8)
    slope = synthesis.wave_slope_midship(real)
    t = real.time_s
    ok = np.isfinite(real.omega)
    om, a, eps = real.omega[ok], real.amplitude[ok], real.phase[ok]
    k = om**2 / G
    u, mu = 5.0, 2.0

    def eta(y):  # earth frame, hull point at midship, transverse offset y (port)
        big_x = u * t
        return np.sum(a[:, None] * np.cos(k[:, None] * (big_x * np.cos(mu) + y * np.sin(mu))
                                          - om[:, None] * t + eps[:, None]), axis=0)

    dy = 1e-3
    fd = (eta(dy) - eta(-dy)) / (2 * dy)
    np.testing.assert_allclose(slope, fd, atol=1e-5 * np.abs(fd).max())
    head = synthesis.irregular_sea(4.0, 9.0, 5.0, np.pi, 120.0, 0.5, seed=8)
    assert np.abs(synthesis.wave_slope_midship(head)).max() < 1e-12


# ------------------------------------------------------------------------------------------------
# regular waves
@pytest.mark.independent
def test_regular_wave_head_seas():
    """Regular head-sea wave against its closed forms: period, encounter frequency, crest speed."""
    rw = regular_mod.regular_wave(6.0, 8.0, np.pi, length_m=262.0, crest_x0_m=131.0)
    assert rw.period_s == pytest.approx(np.sqrt(2 * np.pi * 262.0 / G))
    assert rw.omega_e == pytest.approx(rw.omega + rw.omega**2 * 8.0 / G)
    assert rw.encounter_period_s == pytest.approx(2 * np.pi / rw.omega_e)
    assert rw.crest_speed_m_s == pytest.approx(-(G / rw.omega + 8.0))  # towards the stern
    t = np.linspace(0.0, 3.0, 7)
    xc = rw.crest_position(t)
    assert np.all(np.diff(xc) < 0)
    np.testing.assert_allclose(rw.elevation(xc, t), 3.0, rtol=1e-12)


@pytest.mark.independent
def test_regular_wave_following_overtaken_and_overtaking():
    """Regular following waves against closed forms: crest speed c - U, apparent length, riding
    with the wave."""
    slow = regular_mod.regular_wave(4.0, 3.0, 0.0, period_s=10.0, crest_x0_m=10.0)
    assert slow.crest_speed_m_s == pytest.approx(G * 10 / (2 * np.pi) - 3.0)  # waves overtake: forward
    fast = regular_mod.regular_wave(4.0, 15.0, 0.0, period_s=6.0, crest_x0_m=10.0)
    c = G * 6 / (2 * np.pi)
    assert fast.omega_e_signed < 0
    assert fast.crest_speed_m_s == pytest.approx(c - 15.0) and fast.crest_speed_m_s < 0
    for rw in (slow, fast):
        t = np.array([0.0, 0.5, 1.0])
        xc = rw.crest_position(t)
        np.testing.assert_allclose(rw.elevation(xc, t), 2.0, rtol=1e-12)
        assert np.all(np.sign(np.diff(xc)) == np.sign(rw.crest_speed_m_s))
        assert rw.apparent_length_m == pytest.approx(rw.length_m)
    oblique = regular_mod.regular_wave(4.0, 5.0, np.radians(60), length_m=100.0)
    assert oblique.apparent_length_m == pytest.approx(200.0)
    xc = oblique.crest_position(np.linspace(0, 100, 50))
    assert np.all((xc >= 0) & (xc < 200.0))
    beam = regular_mod.regular_wave(4.0, 5.0, np.pi / 2, length_m=100.0)
    assert np.isinf(beam.apparent_length_m) and np.isnan(beam.crest_position(1.0))
    riding = regular_mod.regular_wave(4.0, G, 0.0, period_s=2 * np.pi)  # phase speed g/omega = U
    assert np.isinf(riding.encounter_period_s) and riding.crest_speed_m_s == 0.0
    with pytest.raises(InputError):
        regular_mod.regular_wave(4.0, 5.0, 0.0, length_m=100.0, period_s=8.0)


@pytest.mark.independent
def test_hull_averaged_slope_is_the_mean_slope_over_the_waterplane():
    """Independent check: average the point slope d eta/dy over a grid on the waterplane."""
    L, B = 120.0, 30.0
    real = synthesis.irregular_sea(4.0, 9.0, 3.0, np.deg2rad(60.0), 200.0, 0.5, seed=5)
    avg = synthesis.wave_slope_hull_averaged(real, L, B)
    # slope at a point (x, y) of one component: k sin(mu) a sin(... - k x cos mu - k y sin mu ...)
    # mean over the rectangle of cos(k x cos mu) cos(k y sin mu) (the sine parts cancel by
    # symmetry), by fine trapezoid integration in x and in y separately
    on, cell, ph, k, s, mu = real._active
    xs = np.linspace(-L / 2, L / 2, 8001)
    ys = np.linspace(-B / 2, B / 2, 2001)
    mx = np.trapezoid(np.cos(np.outer(k * np.cos(mu), xs)), xs, axis=1) / L
    my = np.trapezoid(np.cos(np.outer(k * np.sin(mu), ys)), ys, axis=1) / B
    mean_fac = mx * my
    ref = synthesis._synthesise(real, -1j * s * k * np.sin(mu) * mean_fac * ph)
    assert np.max(np.abs(avg - ref)) < 1e-3 * np.max(np.abs(ref))
    assert np.std(avg) < np.std(synthesis.wave_slope_midship(real))


@pytest.mark.equivalence
def test_compiled_bin_sums_equal_numpy_bincount_bit_for_bit():
    """synthesis._synthesise sums the components into FFT bins with a compiled pass
    (sea._kernels.bin_spectrum); it must give the bits of the numpy formulation written here:
    a bincount per series and part, times n / 2, the DC term real times n."""
    from polarguide.sea._kernels import bin_spectrum

    rng = np.random.default_rng(5)
    n_lead, n_bins, n_extra, n_comp, n_fft = 3, 40, 4, 2000, 90
    cell = rng.integers(0, n_lead * n_bins, n_comp)
    values = rng.normal(size=(n_comp, n_extra)) + 1j * rng.normal(size=(n_comp, n_extra))
    ref = np.zeros((n_extra, n_lead * n_bins), complex)
    for j in range(n_extra):
        ref[j] = (np.bincount(cell, values[:, j].real, n_lead * n_bins)
                  + 1j * np.bincount(cell, values[:, j].imag, n_lead * n_bins))
    ref = np.moveaxis(ref.reshape(n_extra, n_lead, n_bins), 0, 1)
    want = np.zeros((n_lead, n_extra, n_fft // 2 + 1), complex)
    want[..., :n_bins] = ref * (n_fft / 2.0)
    want[..., 0] = ref[..., 0].real * n_fft
    got = np.zeros_like(want)
    bin_spectrum(cell, values, n_bins, n_fft / 2.0, float(n_fft), got, got)
    np.testing.assert_array_equal(got, want)
    # float32 series: the same float64 sums, rounded once into a complex64 spectrum
    acc = np.zeros_like(want)
    got32 = np.zeros(want.shape, np.complex64)
    bin_spectrum(cell, values, n_bins, n_fft / 2.0, float(n_fft), acc, got32)
    np.testing.assert_array_equal(got32, want.astype(np.complex64))
